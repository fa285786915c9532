"""Run a campaign: many scenarios on local processes or a Dask cluster, one table.

Scenario ``i`` of seed ``S`` is drawn from ``(S, i)`` alone and run on a freshly reset
plant, so a campaign's results do not depend on how the scenarios were spread over
workers: :func:`run_campaign` with ``jobs=1``, ``jobs=2`` or a Dask cluster gives the same
results, record for record (but for the wall-clock times).

Examples
--------
>>> table = by_fault([{"kinds": ["estop"], "violations": [], "stop_latency_s": 0.0,
...                    "min_mouth_distance_m": 0.3, "peak_speed_near_face_mps": 0.0}], "drake")
>>> table["estop"]["scenarios"], table["estop"]["violations"], table["stall"]["scenarios"]
(1, 0, 0)
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field

from .runner import CampaignSettings, run_scenario, shrink
from .scenarios import draw_scenario, fault_kinds_for, missing_faults

__all__ = ["run_campaign", "CampaignResult", "by_fault", "run_chunk", "chunks"]

#: how long joining a running Dask scheduler may take (seconds)
CONNECT_TIMEOUT_S = 20.0


def run_chunk(seed: int, indices, settings: CampaignSettings) -> list[dict]:
    """Run scenarios ``indices`` of campaign ``seed`` in this process (a worker's task)."""
    only = getattr(settings, "faults", None)
    return [run_scenario(draw_scenario(seed, i, settings.plant, settings.camera, only), settings)
            for i in indices]


def chunks(n: int, size: int) -> list[range]:
    """``range(n)`` in consecutive pieces of ``size`` (the last may be shorter)."""
    return [range(a, min(n, a + size)) for a in range(0, n, size)]


@dataclass
class CampaignResult:
    seed: int
    plant: str
    results: list[dict]
    wall_s: float
    workers: str
    failures: list[dict] = field(default_factory=list)    # shrunk, with log and command
    camera: str = "sensor"                                 # CampaignSettings.camera

    @property
    def violations(self) -> list[dict]:
        out = []
        for r in self.results:
            for v in r["violations"]:
                out.append({"scenario": r["index"], "kinds": r["kinds"], **v})
        return out

    def table(self) -> dict:
        return by_fault(self.results, self.plant, self.camera)

    def to_json(self) -> dict:
        lat = [r["stop_latency_s"] for r in self.results if r["stop_latency_s"] is not None]
        return {
            "scenarios": len(self.results),
            "seed": self.seed,
            "plant": self.plant,
            "camera": self.camera,
            "violations": self.violations,
            # the logged waits beyond a verified timed bound (robobk.timedlog), reported apart
            "timed_exceeded": [{"scenario": r["index"], "kinds": r["kinds"], **v}
                               for r in self.results for v in r.get("timed_exceeded", [])],
            "by_fault": self.table(),
            "missing_faults": missing_faults(self.plant, self.camera),
            "worst_stop_latency_s": max(lat) if lat else None,
            **({"worst_pulse_latency_s": _worst(self.results, "pulse_latency_s")}
               if self.plant == "sim" else {}),
            "failures": self.failures,
            "wall_s": round(self.wall_s, 2),
            "workers": self.workers,
        }


def by_fault(results, plant: str, camera: str = "sensor") -> dict:
    """The table per fault type: every kind the plant injects, even one no scenario drew."""
    table = {}
    for kind in fault_kinds_for(plant, camera):
        rows = [r for r in results if kind in r["kinds"]]
        lat = [r["stop_latency_s"] for r in rows if r["stop_latency_s"] is not None]
        dist = [r["min_mouth_distance_m"] for r in rows if r["min_mouth_distance_m"] is not None]
        table[kind] = {
            "scenarios": len(rows),
            "violations": sum(1 for r in rows if r["violations"]),
            "worst_stop_latency_s": max(lat) if lat else None,
            "min_mouth_distance_m": min(dist) if dist else None,
            "peak_speed_near_face_mps": max((r["peak_speed_near_face_mps"] for r in rows),
                                            default=None),
        }
        if plant == "sim":          # the firmware's own figure: e-stop press to last step pulse
            table[kind]["worst_pulse_latency_s"] = _worst(rows, "pulse_latency_s")
    return table


def _worst(rows, key):
    vals = [r[key] for r in rows if r.get(key) is not None]
    return max(vals) if vals else None


def run_campaign(n: int, seed: int, settings: CampaignSettings | None = None, jobs: int = 1,
                 cluster: str | None = None, progress=None, out_dir=None,
                 shrink_budget: int = 12) -> CampaignResult:
    """Run ``n`` scenarios of campaign ``seed``; see the module notes.

    ``cluster`` is ``None`` (``jobs`` local processes), ``"local"`` (a Dask LocalCluster
    of ``jobs`` worker processes) or a scheduler address (``tcp://host:8786``).
    ``progress(done, total, violations)`` is called as results come in.  Failing
    scenarios are shrunk and, with ``out_dir``, their logs written to
    ``out_dir/failures/``.
    """
    settings = settings or CampaignSettings()
    size = max(1, min(25, n // max(1, jobs * 8)))
    pieces = chunks(n, size)
    wall0 = time.perf_counter()
    got: list[dict] = []

    def collect(rs):
        got.extend(rs)
        if progress is not None:
            progress(len(got), n, sum(1 for r in got if r["violations"]))

    if cluster is not None:
        workers = _run_dask(seed, pieces, settings, jobs, cluster, collect)
    elif jobs <= 1:
        workers = "1 process"
        for piece in pieces:
            collect(run_chunk(seed, piece, settings))
    else:
        workers = f"{jobs} processes"
        _run_pool(seed, pieces, settings, jobs, collect)
    results = sorted(got, key=lambda r: r["index"])
    res = CampaignResult(seed, settings.plant, results, time.perf_counter() - wall0, workers,
                         camera=settings.camera)
    for r in results:
        if r["violations"]:
            res.failures.append(_report_failure(r, settings, out_dir, shrink_budget))
    return res


def _run_pool(seed, pieces, settings, jobs, collect):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("spawn")) as ex:
        futs = [ex.submit(run_chunk, seed, piece, settings) for piece in pieces]
        for f in as_completed(futs):
            collect(f.result())


def _run_dask(seed, pieces, settings, jobs, cluster, collect) -> str:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError as exc:      # a declared dependency: a missing one is an install error
        from ..errors import RobobkError
        raise RobobkError(f"--cluster: expected dask[distributed] installed, found {exc}") \
            from None
    own = None
    if cluster == "local":
        own = LocalCluster(n_workers=max(1, jobs), threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
        client = Client(own)
        where = f"Dask LocalCluster, {max(1, jobs)} workers"
    else:
        try:
            client = Client(cluster, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as exc:
            from ..errors import RobobkError
            raise RobobkError(f"--cluster {cluster}: expected a running Dask scheduler at "
                              f"that address, found {type(exc).__name__}: {exc}") from None
        where = f"Dask cluster {cluster}, {len(client.scheduler_info()['workers'])} workers"
    try:
        futs = [client.submit(run_chunk, seed, piece, settings, pure=False) for piece in pieces]
        for f in as_completed(futs):
            collect(f.result())
    finally:
        client.close()
        if own is not None:
            own.close()
    return where


def _report_failure(r, settings, out_dir, budget) -> dict:
    from .scenarios import Scenario

    sc = Scenario.from_dict(r["scenario"])
    small, res = shrink(sc, settings, budget=budget)
    entry = {"scenario": r["index"], "kinds": r["kinds"], "violations": r["violations"],
             "shrunk_faults": [f.to_dict() for f in small.faults],
             "shrunk_behaviour": small.behaviour, "still_fails": bool(res["violations"])}
    if out_dir is not None:
        path = os.path.join(str(out_dir), "failures", f"scenario-{sc.seed}-{sc.index}.jsonl")
        if os.path.exists(path):
            os.remove(path)
        run_scenario(small, settings, log_path=path)
        entry["log"] = path
        entry["replay"] = f"robobk replay {path} --rerun"
    return entry


class ProgressBar:
    """A one-line progress bar on a terminal (plain lines elsewhere, every 10 %)."""

    def __init__(self, stream=None, width: int = 30):
        self.stream = stream or sys.stderr
        self.width = width
        self.t0 = time.perf_counter()
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._last_tenth = -1

    def __call__(self, done: int, total: int, bad: int) -> None:
        frac = done / total if total else 1.0
        rate = done / max(1e-9, time.perf_counter() - self.t0)
        bar = "#" * int(frac * self.width) + "." * (self.width - int(frac * self.width))
        line = f"[{bar}] {done}/{total} scenarios, {bad} failing, {rate:.1f}/s"
        if self.tty:
            self.stream.write("\r" + line + ("\n" if done >= total else ""))
        elif int(frac * 10) != self._last_tenth or done >= total:
            self._last_tenth = int(frac * 10)
            self.stream.write(line + "\n")
        self.stream.flush()
