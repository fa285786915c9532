"""The reliability benchmark (for ``make bench``): the fault campaign and fuzzing at scale.

* the campaign: 2,000 Drake scenarios with ``--jobs 2`` (target: ≤ 10 minutes, zero
  violations) and the worst stop latency (event to drives off, simulated; target ≤ 5 ms);
* the campaign on pixels (``--camera pixels``): the first 50 of the same scenarios with the
  camera rendered and the vision pipeline deciding (zero violations), and its rate against the
  sensor campaign's in the same run;
* fuzzed frames: 1,000,000 runs of each libFuzzer target of the firmware (the frame parser;
  the protocol layer with the command table, planner, homing and safety) and 1,000,000
  randomly corrupted frames (one flipped bit) through the host's decoder, counting the
  corrupt frames accepted (target 0) and the steps made without an acknowledged command
  (the protocol target aborts on one);
* fuzzed files: 100,000 mutated data files through the loaders (target: zero crashes).

The campaign on the simulated firmware is an area of its own (``safety-firmware``,
benchmarks/sim_campaign.py): its 100 scenarios take longer than all of this together.

Run ``python -m benchmarks.safety [--quick]``; it prints one JSON object.
"""

from __future__ import annotations

import json
import os
import random
import re
import subprocess
import sys
import tempfile
import time

__all__ = ["bench_safety", "TARGETS"]

TARGETS = {"drake_scenarios": 2000, "drake_wall_s": 600.0, "stop_latency_ms": 5.0,
           "pixel_scenarios": 500, "frames": 1_000_000, "files": 100_000}


def _campaign(n: int, jobs: int, camera: str = "sensor") -> dict:
    from robobk.campaign.engine import run_campaign
    from robobk.campaign.runner import CampaignSettings

    t0 = time.perf_counter()
    res = run_campaign(n, 1, CampaignSettings(camera=camera), jobs=jobs)
    wall = time.perf_counter() - t0
    s = res.to_json()
    sim = sum(r["sim_s"] or 0.0 for r in res.results)
    return {"scenarios": n, "jobs": jobs, "camera": camera, "wall_s": round(wall, 1),
            "scenarios_per_s": round(n / wall, 2), "simulated_s": round(sim, 1),
            "violations": len(s["violations"]),
            "worst_stop_latency_ms": None if s["worst_stop_latency_s"] is None
            else round(s["worst_stop_latency_s"] * 1000, 3),
            "fault_types": len(s["by_fault"]),
            "missing_fault_types": s["missing_faults"]}


def _libfuzzer(name: str, runs: int) -> dict:
    from robobk.hardware.sim import FIRMWARE_DIR, run_make

    r = run_make("fuzz")
    if r.returncode != 0:
        raise RuntimeError(f"make -C firmware fuzz failed: {r.stderr[-500:]}")
    from fuzz.firmware_corpus import write_corpus

    with tempfile.TemporaryDirectory() as d:
        art, work, seeds = (os.path.join(d, x) for x in ("art", "work", "seeds"))
        os.mkdir(art), os.mkdir(work)
        write_corpus(seeds)
        t0 = time.perf_counter()
        p = subprocess.run([str(FIRMWARE_DIR / "build" / "fuzz" / name), f"-runs={runs}",
                            "-max_len=256", "-seed=1", "-timeout=10", f"-artifact_prefix={art}/",
                            work, seeds], capture_output=True, text=True)
        wall = time.perf_counter() - t0
        findings = len(os.listdir(art))
    cov = re.findall(r"cov: (\d+)", p.stderr)
    return {"runs": runs, "wall_s": round(wall, 1), "runs_per_s": round(runs / wall),
            "exit": p.returncode, "findings": findings, "coverage": int(cov[-1]) if cov else None}


def _host_frames(n: int) -> dict:
    from fuzz.host_frames import Finding, check_corruption

    rng = random.Random(1)
    accepted = findings = 0
    t0 = time.perf_counter()
    for _ in range(n):
        payload = rng.randbytes(rng.randint(1, 40))
        try:
            accepted += check_corruption(rng.randrange(256), payload, rng.randrange(1 << 16))
        except Finding:
            findings += 1
    wall = time.perf_counter() - t0
    return {"frames": n, "wall_s": round(wall, 1), "frames_per_s": round(n / wall),
            "corrupt_accepted": findings, "intact_after_flip": accepted}


def _files_chunk(args) -> tuple[int, int, list]:
    from fuzz.loaders import LOADERS, Finding, check_file, mutate, seed_bytes

    start, count = args
    seeds = {k: seed_bytes(k) for k in LOADERS}
    refused = 0
    found = []
    with tempfile.TemporaryDirectory() as d:
        for i in range(start, start + count):
            kind = LOADERS[i % len(LOADERS)]
            try:
                refused += check_file(kind, mutate(seeds[kind], random.Random(i)), d) == "refused"
            except Finding as exc:
                found.append(str(exc)[:200])
    return count, refused, found


def _files(n: int, jobs: int = 2) -> dict:
    import multiprocessing as mp

    size = 2000
    chunks = [(a, min(size, n - a)) for a in range(0, n, size)]
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(jobs) as pool:
        out = pool.map(_files_chunk, chunks)
    wall = time.perf_counter() - t0
    found = [f for _, _, fs in out for f in fs]
    return {"files": n, "jobs": jobs, "wall_s": round(wall, 1), "files_per_s": round(n / wall),
            "refused": sum(r for _, r, _ in out), "crashes": len(found),
            "first_crashes": found[:3]}


def bench_safety(quick: bool = False) -> dict:
    n = 40 if quick else TARGETS["drake_scenarios"]
    frames = 20_000 if quick else TARGETS["frames"]
    npx = 6 if quick else TARGETS["pixel_scenarios"]
    files = 2_000 if quick else TARGETS["files"]
    out = {"campaign_drake": _campaign(n, 2),
           "campaign_drake_pixels": _campaign(npx, 2, "pixels"),
           "libfuzzer_frame": _libfuzzer("fuzz-frame", frames),
           "libfuzzer_protocol": _libfuzzer("fuzz-protocol", frames),
           "host_decoder_corruptions": _host_frames(frames),
           "loader_files": _files(files)}
    c, px = out["campaign_drake"], out["campaign_drake_pixels"]
    px["sensor_rate_over_pixel_rate"] = round(c["scenarios_per_s"] / px["scenarios_per_s"], 1)
    out["targets"] = TARGETS
    out["met"] = {
        "drake_campaign": c["violations"] == 0 and c["wall_s"] <= TARGETS["drake_wall_s"]
        and n >= TARGETS["drake_scenarios"],
        "pixel_campaign": px["violations"] == 0 and npx >= TARGETS["pixel_scenarios"],
        "stop_latency": c["worst_stop_latency_ms"] is not None
        and c["worst_stop_latency_ms"] <= TARGETS["stop_latency_ms"],
        "frames": frames >= TARGETS["frames"] and out["libfuzzer_frame"]["findings"] == 0
        and out["libfuzzer_protocol"]["findings"] == 0
        and out["host_decoder_corruptions"]["corrupt_accepted"] == 0,
        "files": files >= TARGETS["files"] and out["loader_files"]["crashes"] == 0,
    }
    return out


if __name__ == "__main__":         # pragma: no cover
    print(json.dumps(bench_safety(quick="--quick" in sys.argv), indent=1))
