"""``robobk mcc`` against TAPAAL's verifypn on every query of every MCC net of
``tests/data/mcc``: the answers side by side with the contest's reference answers, and the
whole processes' times (part of ``python -m benchmarks.startup``).

The queries shipped with each net: StateSpace (the number of reachable markings; reference:
``StateSpace.oracle``) and ReachabilityDeadlock (``ReachabilityDeadlock.xml``; reference: the
DEADLOCK verdict of ``GenericPropertiesVerdict.xml``).  verifypn answers the deadlock query
with its default (contest) options (``-x 1``: the first query of the XML file), the state space with ``-n -p -q 0 -e -s BFS``.
"""

from __future__ import annotations

import re
import sys

from .model_checker import ROOT
from .model_checker_counters import _spread, _timed

MCC = ROOT / "tests" / "data" / "mcc"
STATE_SPACE_ARGS = ["-n", "-p", "-q", "0", "-e", "-s", "BFS"]


def reference(d, examination: str):
    """The contest's answer: the state count, or ``TRUE``/``FALSE`` (``None`` when unknown)."""
    if examination == "StateSpace":
        m = re.search(r"STATE_SPACE STATES\s+(\d+)", (d / "StateSpace.oracle").read_text())
        return m.group(1) if m else None
    m = re.search(r'reference="DEADLOCK" value="(\w+)"', (d / "GenericPropertiesVerdict.xml").read_text())
    return m.group(1).upper() if m and m.group(1) != "unknown" else None


def answer_of(out: str, examination: str):
    """The answer in a tool's output (both print the contest's lines)."""
    if examination == "StateSpace":
        m = re.search(r"STATE_SPACE STATES (\d+)", out)
    else:
        m = re.search(r"FORMULA \S+-ReachabilityDeadlock-0 (TRUE|FALSE)", out)
    return m.group(1) if m else None


def agrees(ours, theirs, ref) -> bool:
    """Ours answered, verifypn gave the same answer, and so did the contest where it knows."""
    return ours is not None and ours == theirs and ref in (None, ours)


def commands(vp: str, d, examination: str):
    ours = [sys.executable, "-m", "robobk.cli", "mcc", str(d), "--examination", examination]
    if examination == "StateSpace":
        theirs = [vp, *STATE_SPACE_ARGS, str(d / "model.pnml")]
    else:
        theirs = [vp, "-x", "1", str(d / "model.pnml"), str(d / "ReachabilityDeadlock.xml")]
    return ours, theirs


def query_rows(vp: str, repeats: int, env: dict) -> list[dict]:
    """One row per net and examination: the three answers, whether they agree, and the
    medians (min–max) of both tools' whole processes, run back to back."""
    rows = []
    for d in sorted(p.parent for p in MCC.glob("*/model.pnml")):
        for examination in ("StateSpace", "ReachabilityDeadlock"):
            ours, theirs = commands(vp, d, examination)
            times = {"wall": [], "cpu": [], "vp_wall": [], "vp_cpu": []}
            got = {}
            for _ in range(repeats):
                w, c, r = _timed(ours, env=env)
                times["wall"].append(w)
                times["cpu"].append(c)
                got["ours"] = answer_of(r.stdout, examination)
                w, c, v = _timed(theirs)
                times["vp_wall"].append(w)
                times["vp_cpu"].append(c)
                got["verifypn"] = answer_of(v.stdout + v.stderr, examination)
            ref = reference(d, examination)
            agree = agrees(got["ours"], got["verifypn"], ref)
            rows.append({"net": d.name, "examination": examination, "ours": got["ours"],
                         "verifypn": got["verifypn"], "reference": ref, "agree": agree,
                         **{k: _spread(v) for k, v in times.items()}})
    return rows


def _s(sp):
    return "–" if not sp else f"{sp['median']:.3f} ({sp['min']:.3f}–{sp['max']:.3f})"


def to_markdown(rows: list[dict], repeats: int) -> str:
    L = [f"`robobk mcc DIR --examination E` against verifypn on every query shipped with the MCC "
         f"nets (StateSpace: `{' '.join(STATE_SPACE_ARGS)}`; ReachabilityDeadlock: verifypn's "
         f"default options, `-x 1 model.pnml ReachabilityDeadlock.xml`); reference answers from the contest's "
         f"`StateSpace.oracle` and `GenericPropertiesVerdict.xml`. Whole processes, seconds, median "
         f"of {repeats} runs (min–max), back to back. `robobk mcc` builds the full reachability "
         "graph with the compiled engine (its start-up: about a second), whatever the net's size.",
         "", "| net | examination | ours | verifypn | reference | agree | ours wall s | verifypn wall s "
         "| ours CPU s | verifypn CPU s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append(f"| {r['net']} | {r['examination']} | {r['ours']} | {r['verifypn']} | "
                 f"{r['reference'] or 'unknown'} | {'yes' if r['agree'] else 'NO'} | {_s(r['wall'])} | "
                 f"{_s(r['vp_wall'])} | {_s(r['cpu'])} | {_s(r['vp_cpu'])} |")
    bad = [f"{r['net']} {r['examination']}" for r in rows if not r["agree"]]
    L += ["", f"All {len(rows)} answers agree with verifypn and the reference." if not bad else
          f"DISAGREEMENTS: {', '.join(bad)}."]
    return "\n".join(L)
