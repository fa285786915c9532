"""Benchmark of the voice commands (for ``make bench``): recognition, latency and false
commands on speech synthesised with espeak-ng and mixed by sox with pink noise and babble
(:mod:`robobk.voice.corpus`), through the shipped ``models/voice.yaml``.

* recognition: each phrase said ``N`` times (stop 100, the others 30; ``--quick`` 20 and
  5) in a dozen voices, 130..200 words/min, pitch 20..80, level -3..-12 dBFS; recognised
  when its phrase is heard within 1 s of the end of its voice (the issue's target for
  "stop": >= 95 %);
* latency: audio time from the end of the voice to the chunk in which the phrase is
  heard (median, p95, max);
* false commands per hour: the background alone (noise and three babbling talkers), one
  hour (``--quick``: 4 minutes), by phrase (the target: fewer than one an hour);
* decoding speed: audio seconds per CPU-second of the spotter (real-time factor).

Run ``python -m benchmarks.voice [--quick]``; it prints one JSON object.
"""

from __future__ import annotations

import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["bench_voice", "CONDITION"]

#: the background's levels (dB against the voice's -3 dBFS peak)
CONDITION = {"noise_db": -40.0, "babble_db": -30.0}


def _q(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else None


def bench_voice(quick: bool = False) -> dict:
    import random

    from robobk.voice.config import load_voice_config
    from robobk.voice.corpus import background, command_stream, score
    from robobk.voice.spotter import Spotter, wav_chunks

    cfg = load_voice_config()
    n_stop, n_other = (20, 5) if quick else (100, 30)
    minutes = 4 if quick else 60
    phrases = ["stop"] * n_stop + [c.phrase for c in cfg.commands if c.phrase != "stop"] * n_other
    random.Random(7).shuffle(phrases)
    out: dict = {"condition": CONDITION, "quick": quick}
    with tempfile.TemporaryDirectory(prefix="robobk-bench-voice-") as d:
        wav = Path(d) / "commands.wav"
        truth = command_stream(wav, phrases, seed=11, **CONDITION)
        t0 = time.process_time()
        heard = list(Spotter(cfg).run(wav_chunks(wav, cfg.chunk_s)))
        cpu = time.process_time() - t0
        sc = score(truth, heard)
        audio = truth[-1].end + 2.0
        out["recognition"] = {
            p: {"said": v["said"], "recognised": v["recognised"],
                "rate": round(v["recognised"] / v["said"], 3),
                "latency_median_s": round(statistics.median(v["latency_s"]), 2)
                if v["latency_s"] else None,
                "latency_p95_s": round(_q(v["latency_s"], 0.95), 2) if v["latency_s"] else None,
                "latency_max_s": round(max(v["latency_s"]), 2) if v["latency_s"] else None}
            for p, v in sc["phrases"].items()}
        out["false_during_commands"] = len(sc["false"])
        out["realtime_factor"] = round(audio / cpu, 1)
        false: dict[str, int] = {}
        for k in range(minutes // 2):           # two-minute backgrounds, each its own seed
            bg = background(Path(d) / "bg.wav", 120.0, seed=100 + k, **CONDITION)
            for h in Spotter(cfg).run(wav_chunks(bg, cfg.chunk_s)):
                false[h.phrase] = false.get(h.phrase, 0) + 1
        hours = minutes / 60
        out["background_minutes"] = minutes
        out["false_per_hour"] = {p: round(false.get(p, 0) / hours, 1)
                                 for p in [c.phrase for c in cfg.commands]}
    stop = out["recognition"].get("stop", {})
    out["pass"] = {"stop_95_within_1s": stop.get("rate", 0) >= 0.95,
                   "under_1_false_per_hour": sum(out["false_per_hour"].values()) < 1}
    return out


def to_markdown(r: dict) -> str:
    ok = lambda b: "meets" if b else "**misses**"  # noqa: E731
    rows = ["| phrase | recognised within 1 s | latency median / p95 / max | false per hour |",
            "|---|---|---|---|"]
    for p, v in r["recognition"].items():
        rows.append(f"| {p} | {v['recognised']} of {v['said']} ({100 * v['rate']:.0f} %) | "
                    f"{v['latency_median_s']} / {v['latency_p95_s']} / {v['latency_max_s']} s | "
                    f"{r['false_per_hour'].get(p)} |")
    c = r["condition"]
    return "\n".join(rows + [
        "", f"Targets (issue 20, for \"stop\"): >= 95 % within 1 s ({ok(r['pass']['stop_95_within_1s'])}); "
        f"fewer than one false command per hour of background "
        f"({ok(r['pass']['under_1_false_per_hour'])}).",
        "", f"espeak-ng voices mixed by sox over pink noise at {c['noise_db']:g} dB and three "
        f"babbling talkers at {c['babble_db']:g} dB (peaks against the voice's -3 dBFS); "
        f"{r['background_minutes']} minutes of that background alone for the false commands; "
        f"{r['false_during_commands']} false commands among the commands; the spotter decodes "
        f"{r['realtime_factor']}x faster than real time (one core, under this run's load)."])


if __name__ == "__main__":
    print(json.dumps(bench_voice(quick="--quick" in sys.argv), indent=2))
