"""The model checker on nets with counters, the whole ``robobk check``, the
partial-order reduction and the first run after install (``make bench``,
section "petri-counters").

Run alone: ``python -m benchmarks.model_checker_counters [--quick]``.

Nets with counters (:mod:`petri.examples`): philosophers with a butler who
seats at most ``n - 1`` (``seats`` holds up to ``n - 1`` tokens), readers and
writers over ``n`` read tokens (a writer's arcs weigh ``n``), and producers
and consumers around a bounded buffer (two counters).  For each net, in the
same run and back to back, ``repeats`` times: our ``count_states`` in a fresh
process, SPIN's BFS on the same net, and the whole ``robobk check --json``
process (interpreter start, imports, loading the cached kernels, the search
and every analysis) beside a bare process that only loads the net and counts
its states (the "bare exploration" the whole command is compared with).  Figures are medians with their min–max spread; the
machine's 1-minute load average is recorded beside each net.  The first run
after install is measured with an empty numba cache (``NUMBA_CACHE_DIR``).
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .model_checker import ROOT, _net_spec, cli, ours, spin

TARGETS = {"check_states_per_s": 1_000_000, "x_spin": 4, "bytes_per_state_64": 32,
           "check_over_count": 1.3}
NETS = [("butler", 12), ("rw", 14), ("buffer", "9,9,16")]
QUICK_NETS = [("butler", 8), ("rw", 9), ("buffer", "5,5,8")]
POR_NETS = [("phil", 10), ("phil", 14), ("mccphil", 8), ("butler", 10)]


def _spread(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "runs": len(xs)}


def _child_cpu():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _timed(cmd, env=None, timeout=900, check=False):
    """``(wall seconds, CPU seconds, result)`` of one child process (CPU time: user +
    system of the child, which the machine's load changes less than the wall time)."""
    c0, t0 = _child_cpu(), time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=timeout,
                       check=check)
    return time.perf_counter() - t0, _child_cpu() - c0, r


def _robobk(args, env=None, timeout=900):
    dt, _, r = _timed([sys.executable, "-m", "robobk.cli", *args], env, timeout)
    return dt, r


def check_process(path, por=False):
    """Wall and CPU seconds of one whole ``robobk check --json`` process, and its summary."""
    dt, cpu, r = _timed([sys.executable, "-m", "robobk.cli", "check", str(path), "--json"]
                        + (["--por"] if por else []))
    if r.returncode not in (0, 1):
        raise RuntimeError(f"robobk check {path} failed: {r.stderr.strip()[-300:]}")
    return dt, cpu, json.loads(r.stdout)


_BARE = "from petri.io import load_net; from petri.count import count_states; count_states(load_net({path!r}))"


def bare_process(path):
    """Wall and CPU seconds of a process that only loads the net and counts its states."""
    dt, cpu, _ = _timed([sys.executable, "-c", _BARE.format(path=str(path))], check=True)
    return dt, cpu


def bench_net(kind, arg, repeats, tmp):
    from petri.io import save_net

    net = _net_spec(kind, arg)
    path = Path(tmp) / f"{kind}-{arg}.pnml".replace(",", "x")
    save_net(net, path)
    row = {"net": net.name, "places": len(net.places), "transitions": len(net.transitions),
           "load_before": os.getloadavg()[0]}
    o_s, s_s, c_s, b_s, cc_s, bc_s, runs = [], [], [], [], [], [], []
    for _ in range(repeats):  # ours, SPIN, robobk check: back to back, repeatedly
        o = ours(kind, arg)
        o_s.append(o["seconds"])
        runs.append(o)
        s = spin(kind, arg, True)
        s_s.append(s.get("seconds"))
        dt, cpu, summary = check_process(path)
        c_s.append(dt)
        cc_s.append(cpu)
        dt, cpu = bare_process(path)
        b_s.append(dt)
        bc_s.append(cpu)
    o = runs[0]
    row.update(states=o["states"], edges=o["edges"], engine=o["engine"],
               rss_bytes_per_state=min(r["rss_bytes"] for r in runs) / o["states"],
               array_bytes_per_state=o["array_bytes"] / o["states"],
               ours_seconds=_spread(o_s), spin_bfs_seconds=_spread(s_s), check_seconds=_spread(c_s),
               bare_process_seconds=_spread(b_s), check_cpu_seconds=_spread(cc_s),
               bare_cpu_seconds=_spread(bc_s),
               spin_states=s.get("states"), spin_error=s.get("error"),
               check_states=summary["states"], check_bound=summary.get("bound"),
               load_after=os.getloadavg()[0])
    if row["spin_bfs_seconds"]:
        row["x_spin"] = row["spin_bfs_seconds"]["median"] / row["ours_seconds"]["median"]
    row["check_states_per_s"] = o["states"] / row["check_seconds"]["median"]
    row["check_over_count"] = row["check_seconds"]["median"] / row["bare_process_seconds"]["median"]
    row["check_cpu_us_per_state"] = 1e6 * row["check_cpu_seconds"]["median"] / o["states"]
    row["check_over_count_cpu"] = row["check_cpu_seconds"]["median"] / row["bare_cpu_seconds"]["median"]
    return row


_POR = r"""
import json, sys
sys.path.insert(0, {root!r})
from benchmarks.model_checker import _net_spec
from petri.count import count_states
from petri.por import reduced_graph
net = _net_spec({kind!r}, {arg!r})
c = count_states(net)
g = reduced_graph(net)
print(json.dumps({{"net": net.name, "full_states": c.states, "full_deadlocks": c.deadlocks,
                  "reduced_states": g.num_states, "reduced_deadlocks": len(g.deadlocks()),
                  "reduced_seconds": g.seconds, "full_seconds": c.seconds,
                  "fully_expanded": g.reduction["fully_expanded"]}}))
"""


def bench_por(nets):
    out = []
    for kind, arg in nets:
        r = subprocess.run([sys.executable, "-c", _POR.format(root=str(ROOT), kind=kind, arg=arg)],
                           capture_output=True, text=True, cwd=ROOT, timeout=900)
        if r.returncode != 0:
            out.append({"net": f"{kind} {arg}", "error": r.stderr.strip()[-300:]})
            continue
        out.append(json.loads(r.stdout.strip().splitlines()[-1]))
    return out


def first_run():
    """``robobk check --engine compiled`` on the feeding net with an empty kernel cache, then
    again (without ``--engine`` a net this small never loads the kernels)."""
    net = ROOT / "models" / "feeding.net.yaml"
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        first, _ = _robobk(["check", "--engine", "compiled", str(net)], env=env)
        second, _ = _robobk(["check", "--engine", "compiled", str(net)], env=env)
    return {"first_seconds": first, "cached_seconds": second, "load": os.getloadavg()[0]}


def bench_counters(quick: bool = False) -> dict:
    """Measure; returns a JSON-ready dict (rendered by :func:`to_markdown`)."""
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    t0 = time.perf_counter()
    repeats = 2 if quick else 3
    with tempfile.TemporaryDirectory() as tmp:
        rows = [bench_net(k, a, repeats, tmp) for k, a in (QUICK_NETS if quick else NETS)]
    return {"commit": commit, "repeats": repeats, "nets": rows,
            "por": bench_por(POR_NETS[:2] if quick else POR_NETS), "first_run": first_run(),
            "targets": TARGETS, "seconds": time.perf_counter() - t0, "quick": quick}


def _s(sp, d=2):
    if not sp:
        return "–"
    return f"{sp['median']:.{d}f} ({sp['min']:.{d}f}–{sp['max']:.{d}f})"


def to_markdown(res: dict) -> str:
    t = res["targets"]
    L = [f"Commit `{res['commit']}`; each figure the median of {res['repeats']} runs (min–max), our "
         "`count_states` (fresh process), SPIN's BFS (`-O2 -DSAFETY -DNOREDUCE -DBFS`, pan's search "
         "time), the whole `robobk check --json` process and a bare process that loads the net and "
         "counts its states (wall times from start to exit) run back to back on each net.", "",
         "| net | places | states | edges | ours s | SPIN BFS s | ours / SPIN | `robobk check` s | "
         "check states/s | check / bare process | check CPU s | CPU µs/state | check / bare (CPU) | "
         "B/state (RSS) | load |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in res["nets"]:
        L.append(f"| {r['net']} | {r['places']} | {r['states']:,} | {r['edges']:,} | "
                 f"{_s(r['ours_seconds'])} | {_s(r['spin_bfs_seconds'])} | "
                 f"{r.get('x_spin', 0):.1f}× | {_s(r['check_seconds'])} | "
                 f"{r['check_states_per_s']:,.0f} | {r['check_over_count']:.2f}× | "
                 f"{_s(r.get('check_cpu_seconds'))} | {r.get('check_cpu_us_per_state', 0):.2f} | "
                 f"{r.get('check_over_count_cpu', 0):.2f}× | {r['rss_bytes_per_state']:.1f} | {r['load_before']:.1f}–{r['load_after']:.1f} |")
    big = [r for r in res["nets"] if r["states"] >= 4_000_000] or res["nets"]
    L += ["", "Targets (issue 14) on the nets with counters of ≥ 4 M states:", ""]
    for r in big:
        ok = lambda c: "met" if c else "NOT met"  # noqa: E731
        L.append(f"- {r['net']}: whole `robobk check` {r['check_states_per_s']:,.0f} states/s "
                 f"(≥ {t['check_states_per_s']:,}: {ok(r['check_states_per_s'] >= t['check_states_per_s'])}); "
                 f"{r.get('x_spin', 0):.1f}× SPIN's BFS (≥ {t['x_spin']}×: {ok(r.get('x_spin', 0) >= t['x_spin'])}); "
                 f"check / bare exploration process {r['check_over_count']:.2f}× (≤ {t['check_over_count']}×: "
                 f"{ok(r['check_over_count'] <= t['check_over_count'])}); "
                 f"{r['rss_bytes_per_state']:.1f} B/state RSS, {r['array_bytes_per_state']:.1f} in arrays "
                 f"({r['places']} places; ≤ {t['bytes_per_state_64']}: "
                 f"{ok(r['rss_bytes_per_state'] <= t['bytes_per_state_64'])}).")
    L += ["", "Partial-order reduction (`petri.por.reduced_graph`, deadlock mode) against the full "
          "count:", "", "| net | full states | reduced states | reduction | deadlocks (full / reduced) "
          "| fully expanded |", "|---|---|---|---|---|---|"]
    for r in res["por"]:
        if "error" in r:
            L.append(f"| {r['net']} | did not run: {r['error']} | | | | |")
            continue
        L.append(f"| {r['net']} | {r['full_states']:,} | {r['reduced_states']:,} | "
                 f"{r['full_states'] / r['reduced_states']:.1f}× | {r['full_deadlocks']} / "
                 f"{r['reduced_deadlocks']} | {r['fully_expanded']:,} |")
    f = res["first_run"]
    L += ["", f"First `robobk check --engine compiled models/feeding.net.yaml` with an empty kernel cache: "
          f"{f['first_seconds']:.1f} s; the next one (kernels cached): {f['cached_seconds']:.1f} s "
          f"(load {f['load']:.1f}). `make setup` runs `python -m petri.warm`, so after setup the first "
          "check is a cached one."]
    L.append(f"\n_Benchmark time: {res['seconds']:.0f} s{' (quick run)' if res.get('quick') else ''}._")
    return "\n".join(L)


def main(argv=None) -> int:
    return cli("python -m benchmarks.model_checker_counters", __doc__.split("\n\n")[0],
               bench_counters, to_markdown, argv)


if __name__ == "__main__":
    sys.exit(main())
