"""``make bench``: run every area's benchmark and write ``docs/benchmarks.md``.

Each area exposes a function returning a dict of measured figures; when the
area's module also has ``to_markdown(result) -> str`` that renders its
section, otherwise the figures are listed as a table.  The page records the
machine, the command and the date, so figures from different machines are
never mixed up.  ``--only NAME`` runs one area and keeps the page's other
sections from their earlier runs on the same machine (each section states the
run, commit and load that measured it; a page from another machine is refused,
exit 2); ``--quick`` asks each area for a shorter run (for a smoke test of the
benchmark itself), ``--quick-section NAME`` asks only that area (its section
says so).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import inspect
import json
import os
import platform
import subprocess
import sys
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from . import (arm_model, camera, firmware, model_checker, model_checker_counters, panel, safety, sim,
               sim_campaign, startup, vision, voice)

#: (name, title, module, its benchmark function)
SECTIONS = [
    ("petri", "Model checker (state space)", model_checker, model_checker.bench_petri),
    ("petri-counters", "Model checker: nets with counters, robobk check, reduction, first run",
     model_checker_counters, model_checker_counters.bench_counters),
    ("startup", "Start-up and small nets: robobk check against verifypn", startup,
     startup.bench_startup),
    ("model", "Arm model (kinematics, Drake checks)", arm_model, arm_model.bench_model),
    ("sim", "Supervisor and simulated meal", sim, sim.bench_sim),
    ("firmware", "Firmware (simulated cycles under simavr)", firmware, firmware.bench_firmware),
    ("panel", "Web panel (page liveness)", panel, panel.bench_panel),
    ("camera", "Web panel: the camera view (frames per second to the page)", camera,
     camera.bench_camera),
    ("vision", "Vision (detectors, servoing, camera meal)", vision, vision.bench_vision),
    ("voice", "Voice commands (keyword spotting in noise and babble)", voice, voice.bench_voice),
    ("safety", "Reliability (fault campaign, fuzzing)", safety, safety.bench_safety),
    ("safety-firmware", "Reliability on the simulated firmware (fault campaign)", sim_campaign,
     sim_campaign.bench_sim_campaign),
]


def machine() -> dict:
    import psutil

    cpu = platform.processor() or ""
    try:                                # the model name is the one figure psutil lacks
        cpu = next(line.split(":", 1)[1].strip() for line in
                   Path("/proc/cpuinfo").read_text().splitlines() if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                            capture_output=True, text=True).stdout.strip()
    load = ", ".join(f"{x:.1f}" for x in psutil.getloadavg())
    return {"cpu": cpu, "cores": psutil.cpu_count(), "memory":
            f"{psutil.virtual_memory().total / 2**30:.1f} GiB", "load_at_start": load,
            "python": platform.python_version(), "os": platform.platform(), "commit": commit}


def _call(fn, quick: bool):
    kwargs = {"quick": True} if quick and "quick" in inspect.signature(fn).parameters else {}
    return fn(**kwargs)


def _table(result: dict) -> str:
    lines = ["| figure | value |", "|---|---|"]
    for k, v in result.items():
        if isinstance(v, float):
            v = f"{v:,.3g}" if abs(v) < 1000 else f"{v:,.0f}"
        elif isinstance(v, dict):
            v = ", ".join(f"{a}: {b}" for a, b in v.items())
        lines.append(f"| {k} | {v} |")
    return "\n".join(lines)


#: what must match for sections of one page to be comparable
SAME_MACHINE = ("cpu", "cores", "memory", "python", "os")


def _previous(out: Path, info: dict) -> dict:
    """The sections of the page already at ``out`` that ``--only`` keeps, as
    ``{name: {"run": ..., "markdown": ...}}``.  Sections measured on another
    machine are never mixed with this one's: that is an error."""
    path = out.with_suffix(".json")
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return {}
    except (OSError, ValueError) as exc:
        raise SystemExit(f"bench: {path}: expected the JSON a previous run wrote, found "
                         f"unreadable content ({exc}); run `make bench` to write a whole page")
    theirs = {k: old.get("machine", {}).get(k) for k in SAME_MACHINE}
    ours = {k: info[k] for k in SAME_MACHINE}
    if theirs != ours:
        diff = ", ".join(f"{k}: {theirs[k]!r} there, {ours[k]!r} here"
                         for k in SAME_MACHINE if theirs[k] != ours[k])
        raise SystemExit(f"bench: {path} was measured on another machine ({diff}); "
                         "--only would mix machines on one page: run `make bench` instead")
    kept = {}
    for name, sec in old.get("sections", {}).items():
        if isinstance(sec, dict) and "markdown" in sec and "run" in sec:
            kept[name] = sec
    return kept


def _provenance(run: dict) -> str:
    quick = " (its shorter run)" if run.get("quick") else ""
    return (f"_Measured by `{run['command']}`{quick} on {run['date']}, commit `{run['commit']}`, "
            f"load average at the start {run['load_at_start']}; section time "
            f"{run['seconds']:.1f} s._")


def write_page(out: Path, info: dict, sections: dict) -> list[str]:
    """Write the Markdown page and its JSON from ``sections`` (name → run, markdown, figures)."""
    first: dict[str, str] = {}      # each command once, with the time it started
    for sec in sections.values():
        c, d = sec["run"]["command"], sec["run"]["date"]
        first[c] = min(d, first.get(c, d))
    runs = sorted((d, c) for c, d in first.items())
    parts = [
        "# Benchmarks",
        "",
        f"Machine: {info['cpu']}, {info['cores']} cores, {info['memory']}; Python {info['python']}; "
        f"{info['os']}.",
        "",
        "Written by " + "; ".join(f"`{c}` ({d})" for d, c in runs) + ". Each section says which "
        "run measured it, at which commit and under which load; all ran on this machine.",
        "",
        "Peers named in a section ran in the same run on the same machine. Targets come from the "
        "issues; a figure that misses its target says so.",
    ]
    for name, title, _mod, _fn in SECTIONS:
        if name in sections:
            parts += ["", f"## {title}", "", sections[name]["markdown"], "",
                      _provenance(sections[name]["run"])]
    results = {"machine": {k: info[k] for k in SAME_MACHINE}, "sections": sections}
    out.write_text("\n".join(parts) + "\n", encoding="utf-8")
    out.with_suffix(".json").write_text(json.dumps(results, indent=2, default=str) + "\n",
                                        encoding="utf-8")
    return parts


def _unwritable(out: Path) -> str:
    """Why the page cannot be written at ``out`` (empty when it can)."""
    for path in (out, out.with_suffix(".json")):
        if path.is_dir():
            return f"{path} is a directory"
        if path.exists() and not os.access(path, os.W_OK):
            return f"{path} is not writable"
    if out.suffix != ".md":
        return f"a name ending {out.suffix or 'in no suffix'!r}, not '.md'"
    parent = out.parent
    if not parent.is_dir():
        return f"no directory {parent}"
    if not os.access(parent, os.W_OK):
        return f"directory {parent} not writable"
    return ""


def failed_verdicts(res, path="") -> list[str]:
    """The keys (dotted) of ``res`` whose figures say ``"verdict": "FAIL"`` (a benchmark that
    checks a configured bound, e.g. vision's ``placement_mm`` against
    ``feeding.placement_error_mm``).

    >>> failed_verdicts({"a": {"verdict": "PASS"}, "b": {"c": {"verdict": "FAIL"}}})
    ['b.c']
    """
    out = []
    if isinstance(res, dict):
        if res.get("verdict") == "FAIL":
            out.append(path or "(top)")
        for k, v in res.items():
            out += failed_verdicts(v, f"{path}.{k}" if path else str(k))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    ap.add_argument("--only", action="append", choices=[s[0] for s in SECTIONS],
                    help="run this area only (repeatable); the page keeps the other areas' "
                         "sections from its previous run on this machine, each with its own date")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--quick-section", action="append", default=[], metavar="NAME",
                    choices=[s[0] for s in SECTIONS],
                    help="the shorter run for this area only (repeatable); the page says so")
    ap.add_argument("--out", default=str(ROOT / "docs" / "benchmarks.md"))
    args = ap.parse_args(argv)
    import psutil

    out = Path(args.out)
    problem = _unwritable(out)
    if problem:                      # said before an hour of measuring, not after it
        print(f"bench: --out {out}: expected a Markdown file to write (its JSON goes beside "
              f"it), found {problem}", file=sys.stderr)
        return 2
    info = machine()
    command = "make bench" if not (args.only or args.quick or args.quick_section) else \
        "python -m benchmarks " + " ".join(sys.argv[1:] if argv is None else argv)
    try:
        sections = _previous(out, info) if args.only else {}
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        return 2
    failed = False
    for name, title, mod, fn in SECTIONS:
        if args.only and name not in args.only:
            continue
        print(f"bench: {title} …", file=sys.stderr, flush=True)
        run = {"command": command, "commit": info["commit"],
               "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
               "load_at_start": ", ".join(f"{x:.1f}" for x in psutil.getloadavg()),
               "quick": bool(args.quick or name in args.quick_section)}
        t0 = time.perf_counter()
        try:
            res = _call(fn, run["quick"])
        except Exception as exc:  # a broken benchmark is reported, the others still run
            failed = True
            traceback.print_exc()
            res, body = {"error": str(exc)}, f"**Did not run**: {type(exc).__name__}: {exc}"
        else:
            body = mod.to_markdown(res) if hasattr(mod, "to_markdown") else _table(res)
            for where in failed_verdicts(res):   # a measured bound not met fails the run
                failed = True
                print(f"bench: {title}: {where}: FAIL", file=sys.stderr, flush=True)
        run["seconds"] = time.perf_counter() - t0
        sections[name] = {"run": run, "markdown": body, "figures": res}
        print(f"bench: {title}: {run['seconds']:.1f} s", file=sys.stderr, flush=True)
    parts = write_page(out, info, sections)
    print(f"bench: wrote {out} and {out.with_suffix('.json')}", file=sys.stderr)
    print("\n".join(parts))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
