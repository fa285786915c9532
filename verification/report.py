"""Write a verification report: ``report.json``, ``report.md`` and a self-contained ``report.html``.

The HTML page embeds the net drawn by Graphviz (``dot -Tsvg``) and, for every
failed property, the net again with the counterexample's places and
transitions highlighted, followed by the trace step by step with the marking
after each step.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

from petri.errors import PetriError
from petri.io import to_dot
from robobk.htmlreport import render

__all__ = ["write_report", "render_markdown", "render_html", "svg"]


def svg(dot_source: str, engine: str = "dot") -> str:
    """Render DOT to an inline SVG element with Graphviz (``dot``, or ``sfdp`` for big nets).

    Raises
    ------
    RuntimeError
        When Graphviz is not installed (the report would not be complete).
    """
    exe = shutil.which(engine)
    if exe is None:
        raise PetriError(f"Graphviz {engine!r} not found: install the Debian package graphviz")
    out = subprocess.run([exe, "-Tsvg"], input=dot_source, capture_output=True, text=True,
                         timeout=120)
    if out.returncode != 0:
        raise PetriError(f"{engine} failed: {out.stderr.strip()[:300]}")
    text = out.stdout
    i = text.find("<svg")
    return re.sub(r"<!--.*?-->", "", text[i:], flags=re.S) if i >= 0 else text


def _fmt_marking(m: dict) -> str:
    return " + ".join(k if v == 1 else f"{v}·{k}" for k, v in m.items()) or "∅"


def _steps(row):
    """``(step, transition, marking after)`` triples of a property's trace."""
    ms = row.get("markings") or []
    out = [(0, "(initial)", _fmt_marking(ms[0]) if ms else "")]
    times = row.get("times") or []
    for i, t in enumerate(row.get("trace") or []):
        if i < len(times):
            t = f"{t} at {times[i]:g} s"
        out.append((i + 1, t, _fmt_marking(ms[i + 1]) if i + 1 < len(ms) else ""))
    return out


def timed_lines(rep: dict) -> list:
    """The markdown of the timed properties: worst-case bounds, the timeouts they come from."""
    rows = [r for r in rep["properties"] if r.get("timed")]
    if not rows:
        return []
    t = rep.get("timed") or {}
    L = ["", "## Timed properties: worst-case bounds", "",
         f"The net as a time Petri net (state classes), timed by "
         f"`{t.get('config') or 'the net alone'}`"
         + (f", control period {t['period_s']:g} s" if t.get("period_s") else "") + ".", "",
         "| id | formula | bound s | worst case s | verdict |", "|---|---|---|---|---|"]
    for r in rows:
        w = r["timed"]["worst_case"] if r["holds"] else f"> {r['timed']['bound_s']:g}"
        L.append(f"| {r['id']} | `{r['formula']}` | {r['timed']['bound_s']:g} | {w} | {_verdict(r)} |")
    if t.get("timeouts"):
        L += ["", "| place | timeout s | signal | from | latest firing s | transitions |",
              "|---|---|---|---|---|---|"]
        for x in t["timeouts"]:
            L.append(f"| {x['place']} | {x['seconds']:g} | {x['signal']} | {x['source']} | "
                     f"{x['lft_s']:g} | {', '.join(x['transitions']) or '(none)'} |")
    for r in rows:
        if not r["holds"]:
            tt = r["timed"]
            L.append(f"\n{r['id']}: from step {tt['wait_from_step']} ({tt['wait_from_s']:g} s) "
                     + ("time passes for ever" if tt["forever"] else f"no firing reaches the "
                        f"response until {tt['end_s']:g} s") + ".")
    return L


def _verdict(row):
    return "holds" if row["holds"] else "FAILS"


def render_markdown(rep: dict) -> str:
    L = [f"# Verification of net `{rep['net']}`", ""]
    if rep.get("file"):
        L.append(f"Net file: `{rep['file']}`" + (f"; properties: `{rep['properties_file']}`"
                                                  if rep.get("properties_file") else ""))
        L.append("")
    L.append(f"{rep['places']} places, {rep['transitions']} transitions.")
    if not rep["bounded"]:
        L += ["", f"**Unbounded**: places {', '.join(rep['unbounded_places'])} grow without limit "
              f"(pumping sequence: {' '.join(rep['unbounded_trace'])})."]
    else:
        L.append(f"Reachable markings: {rep['states']:,}; edges: {rep['edges']:,}.")
    if rep.get("cross_check"):
        cc = rep["cross_check"]
        L += ["", f"Cross-check with {cc['tool']}: states {cc['their_states']:,} (ours "
              f"{cc['our_states']:,}), deadlock {cc['their_deadlock']} (ours {cc['our_deadlock']}): "
              f"**{'agree' if cc['agree'] else 'MISMATCH'}**."]
    L += ["", "## Properties", "", "| id | property | formula | verdict |", "|---|---|---|---|"]
    for r in rep["properties"]:
        L.append(f"| {r['id']} | {r['text']} | `{r['formula']}` | {_verdict(r)} |")
    L += timed_lines(rep)
    for r in rep["properties"]:
        if r.get("trace") or not r["holds"]:
            kind = r.get("kind") or ("counterexample" if not r["holds"] else "witness")
            L += ["", f"### {r['id']}: {kind}", ""]
            if r.get("structural_invariant") is False:
                L.append("The listed places do not form a P-invariant (structural check).")
            L += ["| step | transition | marking after |", "|---|---|---|"]
            for i, t, m in _steps(r):
                L.append(f"| {i} | {t} | {m} |")
            if r.get("loop_start") is not None:
                L.append(f"\nThe path loops back to step {r['loop_start']} (a lasso).")
    if rep.get("behaviour"):
        b = rep["behaviour"]
        L += ["", "## Behaviour", "", "| property | value |", "|---|---|"]
        for k in ("deadlocks", "bound", "safe", "quasi_live", "live", "reversible", "home_states",
                  "terminal_components"):
            L.append(f"| {k} | {b[k]} |")
        if b["dead_transitions"]:
            L.append(f"| dead transitions | {', '.join(b['dead_transitions'])} |")
        if b["first_deadlock"] is not None:
            L.append(f"| first deadlock reached by | {' '.join(b['first_deadlock']) or '(initial)'} |")
    if rep.get("structural"):
        s = rep["structural"]
        L += ["", "## Structure", ""]
        L.append(f"Free choice: {s['free_choice']}; state machine: {s['state_machine']}; "
                 f"marked graph: {s['marked_graph']}; structurally bounded (covered by P-invariants): "
                 f"{s['structurally_bounded']}.")
        for key, title in (("p_invariants", "P-invariants"), ("t_invariants", "T-invariants")):
            L += ["", f"{title}:"]
            v = s[key]
            if isinstance(v, str):
                L.append(f"- {v}")
            else:
                L += [f"- {' + '.join(n if w == 1 else f'{w}·{n}' for n, w in inv.items())}" for inv in v]
                if not v:
                    L.append("- none")
        for key, title in (("siphons", "Minimal siphons"), ("traps", "Minimal traps")):
            v = s[key]
            L += ["", f"{title}: " + (v if isinstance(v, str) else
                                       "; ".join("{" + ", ".join(x) + "}" for x in v) or "none")]
        if s.get("commoner"):
            c = s["commoner"]
            L += ["", f"Commoner's condition (every minimal siphon holds a marked trap): "
                  f"{c['holds']}" + (f"; the net is free choice, so it is live: {c['live']}"
                                     if c["free_choice"] else "")]
    L += ["", "## Timings", "", "| step | seconds |", "|---|---|"]
    for k, v in rep["timings"].items():
        L.append(f"| {k} | {v:.3f} |")
    return "\n".join(L) + "\n"


#: above this many transitions the layered ``dot`` layout takes minutes; ``sfdp`` takes a second
BIG_NET = 60


def render_html(rep: dict, net) -> str:
    engine = "sfdp" if len(net.transitions) > BIG_NET else "dot"
    traces = []
    for r in rep["properties"]:
        if not (r.get("trace") or not r["holds"]):
            continue
        trace_svg = None
        if r.get("trace"):
            places = set()
            for m in r.get("markings") or []:
                places |= set(m)
            trace_svg = svg(to_dot(net, highlight_places=places,
                                   highlight_transitions=set(r["trace"])), engine)
        traces.append((r, _steps(r), trace_svg))
    rest = render_markdown(rep).split("## Behaviour", 1)
    timed = [r for r in rep["properties"] if r.get("timed")]
    return render("verification", "net-report.html.j2", title=f"Verification of {rep['net']}",
                  rep=rep, net_svg=svg(to_dot(net), engine), traces=traces, timed=timed,
                  rest="## Behaviour" + rest[1] if len(rest) == 2 else None)


def write_report(rep: dict, net, out_dir) -> Path:
    """Write the three files into ``out_dir`` (created if needed); returns the directory."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.json").write_text(json.dumps(rep, indent=2, default=str) + "\n", encoding="utf-8")
    (out / "report.md").write_text(render_markdown(rep), encoding="utf-8")
    (out / "report.html").write_text(render_html(rep, net), encoding="utf-8")
    return out
