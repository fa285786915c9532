"""Start-up and small nets: the whole ``robobk --help`` and ``robobk check`` processes, and
``robobk check`` against TAPAAL's verifypn on every MCC net of ``tests/data/mcc`` (``make
bench``, section "startup").

Run alone: ``python -m benchmarks.startup [--quick]``.

Every figure is a whole process, from start to exit, the way a user runs it: the wall time
and the CPU time (user + system of the child), medians of ``repeats`` runs with their
min–max spread, ours and verifypn's back to back on each net in the same round, so both
see the same load.  verifypn (github: TAPAAL/verifypn, a Model Checking Contest winner)
runs its full state space as in the contest (``-n -p -q 0 -e -s BFS``: no reductions, no
queries, breadth first); its state count must equal ours.  It is found at ``$VERIFYPN``,
else as ``verifypn-linux64`` on the ``PATH``; without it the section fails, naming both.

Also measured: the plain search's rate and the compiled engine's start-up, from which
:data:`petri.quick.PLAIN_MAX_STATES` is chosen, and the first ``robobk check`` of a net
above that threshold with an empty numba cache against the next one (kernels cached).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .mcc_queries import query_rows, to_markdown as queries_markdown
from .model_checker import ROOT, cli
from .model_checker_counters import _spread, _timed

MCC = ROOT / "tests" / "data" / "mcc"
FEEDING = ROOT / "models" / "feeding.net.yaml"
#: issue 22: whole process, median of runs
TARGETS = {"check_feeding_wall": 0.15, "help_wall": 0.2, "over_verifypn_wall": 0.1}
VERIFYPN_ARGS = ["-n", "-p", "-q", "0", "-e", "-s", "BFS"]


def verifypn() -> str:
    path = os.environ.get("VERIFYPN") or shutil.which("verifypn-linux64")
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError("verifypn not found: set VERIFYPN to the verifypn-linux64 binary or put "
                           "it on the PATH (how to build it: docs/verification.md, 'Performance')")
    return path


def robobk(*args):
    return [sys.executable, "-m", "robobk.cli", *args]


def _run(cmd, env=None):
    wall, cpu, r = _timed(cmd, env=env)
    return wall, cpu, r


def _states_verifypn(out: str):
    m = re.search(r"STATE_SPACE STATES (\d+)", out) or re.search(r"[Dd]iscovered states:\s*(\d+)", out)
    return int(m.group(1)) if m else None


def python_env(pycache: str) -> dict:
    """Our children's environment: the tree on the path and a bytecode cache, as an installed
    package has (pip compiles it; a tree imported with PYTHONDONTWRITEBYTECODE set would
    recompile every module of ours in every process, which no user's install does)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(PYTHONPATH=str(ROOT), PYTHONPYCACHEPREFIX=pycache)
    return env


def bench_cases(vp: str, repeats: int, env: dict):
    """The rounds: each round runs every case once, ours and verifypn's back to back, after
    one run of each that is not counted (it fills the bytecode cache)."""
    cases = [("help", robobk("--help"), None), ("check feeding", robobk("check", str(FEEDING)), None)]
    for d in sorted(p.parent for p in MCC.glob("*/model.pnml")):
        cases.append((d.name, robobk("check", "--json", str(d / "model.pnml")),
                      [vp, *VERIFYPN_ARGS, str(d / "model.pnml")]))
    got = {name: {"wall": [], "cpu": [], "vp_wall": [], "vp_cpu": []} for name, _, _ in cases}
    info = {}
    for _, ours, theirs in cases:
        _run(ours, env)
        if theirs:
            _run(theirs)
    loads = [os.getloadavg()[0]]
    for _ in range(repeats):
        for name, ours, theirs in cases:
            wall, cpu, r = _run(ours, env)
            if r.returncode not in (0, 1):
                raise RuntimeError(f"{' '.join(ours[2:])} failed: {r.stderr.strip()[-300:]}")
            got[name]["wall"].append(wall)
            got[name]["cpu"].append(cpu)
            if theirs is None:
                continue
            s = json.loads(r.stdout)
            vwall, vcpu, v = _run(theirs)
            got[name]["vp_wall"].append(vwall)
            got[name]["vp_cpu"].append(vcpu)
            info[name] = {"states": s["states"], "edges": s["edges"],
                          "verifypn_states": _states_verifypn(v.stdout + v.stderr)}
        loads.append(os.getloadavg()[0])
    rows = []
    for name, _, theirs in cases:
        g = got[name]
        row = {"case": name, "wall": _spread(g["wall"]), "cpu": _spread(g["cpu"])}
        if theirs is not None:
            row.update(info[name], vp_wall=_spread(g["vp_wall"]), vp_cpu=_spread(g["vp_cpu"]))
            row["over_verifypn_wall"] = row["wall"]["median"] - row["vp_wall"]["median"]
            row["over_verifypn_cpu"] = row["cpu"]["median"] - row["vp_cpu"]["median"]
        rows.append(row)
    return rows, (min(loads), max(loads))


_RATE = r"""
import json, sys, time
sys.path.insert(0, {root!r})
from petri.io import load_net
from petri.quick import plain_summary, summarise
net = load_net({path!r})
summarise(net, engine="compiled")          # kernels loaded: the search alone below
out = {{}}
for engine, search in (("plain", lambda: plain_summary(net, give_up=10**9)),  # as auto runs it
                       ("compiled", lambda: summarise(net, engine="compiled"))):
    t = time.process_time()
    s = search()
    out[engine] = time.process_time() - t
out["states"] = s.states
print(json.dumps(out))
"""


def threshold_figures(repeats: int, env: dict):
    """The plain search's states per CPU second on each MCC net (in process), and the
    compiled engine's start-up: ``check --engine compiled`` minus ``check --engine plain``
    on the feeding net (11 states: the difference is imports and loading kernels)."""
    rates = []
    for d in sorted(p.parent for p in MCC.glob("*/model.pnml")):
        r = subprocess.run([sys.executable, "-c", _RATE.format(root=str(ROOT), path=str(d / "model.pnml"))],
                           capture_output=True, text=True, cwd=ROOT, timeout=900, check=True, env=env)
        x = json.loads(r.stdout.strip().splitlines()[-1])
        rates.append({"net": d.name, "states": x["states"], "plain_cpu": x["plain"],
                      "compiled_cpu": x["compiled"], "plain_states_per_s": x["states"] / max(x["plain"], 1e-9)})
    plain, compiled = [], []
    for _ in range(repeats):
        plain.append(_run(robobk("check", "--engine", "plain", str(FEEDING)), env)[1])
        compiled.append(_run(robobk("check", "--engine", "compiled", str(FEEDING)), env)[1])
    startup = statistics.median(compiled) - statistics.median(plain)
    big = [r for r in rates if r["states"] >= 10_000] or rates
    rate = statistics.median(r["plain_states_per_s"] for r in big)
    return {"rates": rates, "plain_check_cpu": _spread(plain), "compiled_check_cpu": _spread(compiled),
            "compiled_startup_cpu": startup, "plain_rate": rate, "break_even_states": startup * rate}


def first_run(repeats: int, env: dict):
    """A net above the threshold (the compiled engine): empty numba cache, then cached."""
    from petri.quick import PLAIN_MAX_STATES

    from .model_checker import _net_spec

    n = 3
    while 3 ** n <= PLAIN_MAX_STATES:  # philosophers(n): 3^n states
        n += 1
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "phil.pnml"
        from petri.io import save_net

        save_net(_net_spec("mccphil", n), path)
        firsts, cached = [], []
        for i in range(max(1, repeats // 2)):
            cache = Path(tmp) / f"cache{i}"
            fresh = dict(env, NUMBA_CACHE_DIR=str(cache))
            firsts.append(_run(robobk("check", str(path)), fresh)[:2])
            cached.append(_run(robobk("check", str(path)), fresh)[:2])
    return {"net": f"philosophers({n})", "states": 3 ** n,
            "first_wall": _spread([w for w, _ in firsts]), "first_cpu": _spread([c for _, c in firsts]),
            "cached_wall": _spread([w for w, _ in cached]), "cached_cpu": _spread([c for _, c in cached])}


def instructions(cmd, env=None):
    """Instructions the whole process executes (valgrind's callgrind, millions): unlike the
    times, the same under any load; ``None`` without valgrind."""
    if not shutil.which("valgrind"):
        return None
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd],
                       capture_output=True, text=True, cwd=ROOT, env=env, timeout=1800)
    m = re.search(r"Collected : (\d+)", r.stderr)
    return int(m.group(1)) / 1e6 if m else None


def instruction_counts(vp: str, env: dict) -> dict:
    out = {"help": {"ours": instructions(robobk("--help"), env)},
           "check feeding": {"ours": instructions(robobk("check", str(FEEDING)), env)}}
    for d in sorted(p.parent for p in MCC.glob("*/model.pnml")):
        out[d.name] = {"ours": instructions(robobk("check", "--json", str(d / "model.pnml")), env),
                       "verifypn": instructions([vp, *VERIFYPN_ARGS, str(d / "model.pnml")])}
    return out


def bench_startup(quick: bool = False) -> dict:
    """Measure; returns a JSON-ready dict (rendered by :func:`to_markdown`)."""
    from petri.quick import PLAIN_MAX_STATES

    t0 = time.perf_counter()
    vp = verifypn()
    version = subprocess.run([vp, "-v"], capture_output=True, text=True).stdout.strip().splitlines()
    repeats = 3 if quick else 11
    with tempfile.TemporaryDirectory() as pycache:
        env = python_env(pycache)
        rows, load = bench_cases(vp, repeats, env)
        threshold = threshold_figures(3 if quick else 5, env)
        counts = instruction_counts(vp, env)
        first = first_run(2 if quick else 4, env)
        queries = query_rows(vp, 1 if quick else 3, env)
    return {"queries": queries, "query_repeats": 1 if quick else 3, "repeats": repeats, "rows": rows, "load": load, "verifypn": version[0] if version else vp,
            "threshold": threshold, "plain_max_states": PLAIN_MAX_STATES, "first_run": first,
            "instructions": counts,
            "targets": TARGETS, "seconds": time.perf_counter() - t0, "quick": quick}


def _s(sp, d=3):
    return "–" if not sp else f"{sp['median']:.{d}f} ({sp['min']:.{d}f}–{sp['max']:.{d}f})"


def to_markdown(res: dict) -> str:
    t = res["targets"]
    ok = lambda c: "met" if c else "NOT met"  # noqa: E731
    L = [f"Whole processes (`python -m robobk.cli …`, bytecode cached as in an install), wall and "
         f"CPU seconds, median of {res['repeats']} rounds (min–max); in each round every case once, ours and {res['verifypn']} (`verifypn-linux64 "
         f"{' '.join(VERIFYPN_ARGS)} model.pnml`) back to back. Load average (1 min) during the "
         f"rounds {res['load'][0]:.1f}–{res['load'][1]:.1f} on this machine's cores: under load "
         "the wall time includes waiting for a core, the CPU time does not.", "",
         "| case | states | edges | ours wall s | verifypn wall s | ours − verifypn wall | ours CPU s "
         "| verifypn CPU s | states agree |", "|---|---|---|---|---|---|---|---|---|"]
    for r in res["rows"]:
        if "vp_wall" not in r:
            L.append(f"| `robobk {'--help' if r['case'] == 'help' else 'check models/feeding.net.yaml'}` "
                     f"| | | {_s(r['wall'])} | | | {_s(r['cpu'])} | | |")
            continue
        agree = "yes" if r["verifypn_states"] == r["states"] else f"NO ({r['verifypn_states']})"
        L.append(f"| {r['case']} | {r['states']:,} | {r['edges']:,} | {_s(r['wall'])} | "
                 f"{_s(r['vp_wall'])} | {r['over_verifypn_wall']:+.3f} | {_s(r['cpu'])} | "
                 f"{_s(r['vp_cpu'])} | {agree} |")
    by = {r["case"]: r for r in res["rows"]}
    h, c = by["help"], by["check feeding"]
    mcc = [r for r in res["rows"] if "vp_wall" in r]
    worst = max(mcc, key=lambda r: r["over_verifypn_wall"])
    worst_cpu = max(mcc, key=lambda r: r["over_verifypn_cpu"])
    L += ["", "Targets (issue 22), medians of the whole process:", "",
          f"- `robobk check models/feeding.net.yaml` ≤ {t['check_feeding_wall']} s wall: "
          f"{c['wall']['median']:.3f} s, {ok(c['wall']['median'] <= t['check_feeding_wall'])} "
          f"(CPU {c['cpu']['median']:.3f} s).",
          f"- `robobk --help` ≤ {t['help_wall']} s wall: {h['wall']['median']:.3f} s, "
          f"{ok(h['wall']['median'] <= t['help_wall'])} (CPU {h['cpu']['median']:.3f} s).",
          f"- every MCC net within {t['over_verifypn_wall']} s of verifypn (wall): the largest "
          f"excess {worst['over_verifypn_wall']:+.3f} s on {worst['case']}, "
          f"{ok(worst['over_verifypn_wall'] <= t['over_verifypn_wall'])}; in CPU time "
          f"{worst_cpu['over_verifypn_cpu']:+.3f} s on {worst_cpu['case']}, "
          f"{ok(worst_cpu['over_verifypn_cpu'] <= t['over_verifypn_wall'])}."]
    ins = res.get("instructions") or {}
    if any(v.get("ours") for v in ins.values()):
        L += ["", "Instructions executed by the whole process (valgrind's callgrind, millions; "
              "unlike the times, independent of the load; one run each):", "",
              "| case | ours M | verifypn M | ours / verifypn |", "|---|---|---|---|"]
        for name, v in ins.items():
            o, t = v.get("ours"), v.get("verifypn")
            L.append(f"| {name} | {o:,.0f} | {'' if t is None else f'{t:,.0f}'} | "
                     f"{'' if not t else f'{o / t:.1f}×'} |")
    th = res["threshold"]
    L += ["", f"The plain search's threshold (`petri.quick.PLAIN_MAX_STATES` = "
          f"{res['plain_max_states']:,} states): the compiled engine's start-up is "
          f"{th['compiled_startup_cpu']:.2f} s of CPU (`check --engine compiled` "
          f"{_s(th['compiled_check_cpu'], 2)} against `--engine plain` {_s(th['plain_check_cpu'], 2)} "
          f"on the feeding net), and the plain search explores a median "
          f"{th['plain_rate']:,.0f} states per CPU second on the MCC nets of ≥ 10,000 states, so the "
          f"two break even near {th['break_even_states']:,.0f} states.", "",
          "| net | states | plain search CPU s | compiled search CPU s (kernels loaded) | plain states/s |",
          "|---|---|---|---|---|"]
    for r in th["rates"]:
        L.append(f"| {r['net']} | {r['states']:,} | {r['plain_cpu']:.3f} | {r['compiled_cpu']:.3f} | "
                 f"{r['plain_states_per_s']:,.0f} |")
    f = res["first_run"]
    L += ["", f"First run on a net above the threshold ({f['net']}, {f['states']:,} states, the "
          f"compiled engine) with an empty numba cache: {_s(f['first_wall'], 2)} s wall, "
          f"{_s(f['first_cpu'], 2)} s CPU; the next run (kernels cached): {_s(f['cached_wall'], 2)} s "
          f"wall, {_s(f['cached_cpu'], 2)} s CPU. `make setup` runs `python -m petri.warm`, so after "
          "setup every run is a cached one; nets below the threshold never load the kernels."]
    if res.get("queries"):
        L += ["", queries_markdown(res["queries"], res["query_repeats"])]
    L.append(f"\n_Benchmark time: {res['seconds']:.0f} s{' (quick run)' if res.get('quick') else ''}._")
    return "\n".join(L)


def main(argv=None) -> int:
    return cli("python -m benchmarks.startup", __doc__.split("\n\n")[0], bench_startup,
               to_markdown, argv)


if __name__ == "__main__":
    sys.exit(main())
