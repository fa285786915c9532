"""A logged meal against the verified bounds: the timed properties of the net's property file
checked on what happened (``robobk replay LOG --timed`` and every campaign scenario;
``docs/verification.md``).

The log gives the positions of the run: the start record's marking, and the marking after each
``fire`` and ``forced`` record, at its plant time ``t``.  A signal used as an atom (``u8``: a
stop is pending) is pending from the plant's report of the event that raised it (the ``plant``
record whose event the handling record names as its source, ``plant:NAME``, at that record's
time ``t``) to the ``fire`` or ``reject`` record that handled it.  The report's time, not the
event's own stamp: the model's request latency is the supervisor's (one control period from
the plant's report); how long a plant takes to notice and report an event is the plant's,
judged by P10 and the campaign's pulse latency.  An event posted by another source (a timeout, the panel, the user) is taken as
pending from its handling record (the log does not record when it was posted, so its latency
counts as 0).  The same deterministic observer as the model's (:mod:`petri.tctl`) then
measures each wait from the first position satisfying φ ∧ ¬ψ to the next satisfying ψ.  A wait
longer than the bound is a defect of the model (the timing it assumed) or of the plant (a move
or a reply slower than its timeout allows), and is reported as such; a wait still open at the
end of the log counts to the end record.
"""

from __future__ import annotations

from pathlib import Path

from petri.tctl import holds_at

__all__ = ["positions", "check_log", "describe", "properties_beside", "load_timed_properties",
           "violations"]


def properties_beside(net_file) -> Path | None:
    """``NAME.properties.yaml`` beside ``NAME.net.yaml`` (or ``NAME.pnml``), if it exists."""
    p = Path(net_file)
    for suffix in (".net.yaml", ".net.yml", ".yaml", ".yml", ".pnml", ".xml"):
        if p.name.endswith(suffix):
            cand = p.with_name(p.name[: -len(suffix)] + ".properties.yaml")
            return cand if cand.is_file() else None
    return None


def load_timed_properties(net, net_file):
    """The property file beside ``net_file`` read against ``net``, or None when there is none."""
    from petri.properties import load_properties

    path = properties_beside(net_file) if net_file else None
    return load_properties(path, net) if path else None


def positions(records, signals=()) -> list:
    """``(time, marking dict, pending signals)`` after each record that changes them."""
    signals = set(signals)
    starts = {}                      # index of a plant record -> the signal it raised
    last_plant = {}
    for i, r in enumerate(records):
        if r["kind"] == "plant":
            last_plant[r.get("name")] = i
        elif r["kind"] in ("fire", "reject"):
            ev = r.get("event") or {}
            src = ev.get("source") or ""
            if ev.get("signal") in signals and src.startswith("plant:"):
                j = last_plant.pop(src[len("plant:"):], None)
                if j is not None:
                    starts[j] = ev["signal"]
    out = []
    marking = dict(records[0].get("marking") or {})
    pending = frozenset()
    out.append((records[0]["t"], dict(marking), pending))
    for i, r in enumerate(records[1:], 1):
        kind, t = r["kind"], r["t"]
        if kind == "plant" and i in starts:
            pending = pending | {starts[i]}
            out.append((t, dict(marking), pending))
        elif kind in ("fire", "reject"):
            sig = (r.get("event") or {}).get("signal")
            was = pending
            if sig in signals and sig not in pending:       # posted by another source
                out.append((t, dict(marking), pending | {sig}))
            pending = pending - {sig}
            if kind == "fire":
                marking = dict(r.get("marking") or {})
            if kind == "fire" or pending != was or sig in signals:
                out.append((t, dict(marking), pending))
        elif kind == "forced":
            marking = dict(r.get("marking") or {})
            out.append((t, dict(marking), pending))
    return out


def _waits(pos, prop, end_t):
    """``(worst wait, [violations])`` of one property along the positions."""
    worst, bad, start = 0.0, [], None
    b = float(prop.bound)
    for t, m, pend in pos:
        def value(kind, name, m=m, pend=pend):
            return m.get(name, 0) if kind == "place" else name in pend
        if holds_at(prop.response, value):
            if start is not None:
                w = t - start
                worst = max(worst, w)
                if w > b + 1e-9:
                    bad.append({"from_s": start, "to_s": t, "waited_s": round(w, 6)})
            start = None
        elif start is None and holds_at(prop.premise, value):
            start = t
    if start is not None:
        w = end_t - start
        worst = max(worst, w)
        if w > b + 1e-9:
            bad.append({"from_s": start, "to_s": None, "waited_s": round(w, 6)})
    return worst, bad


def check_log(records, props) -> dict:
    """Each timed property of ``props`` on the logged run: ``ok``, and per property the
    bound, the longest wait the log shows and the waits beyond the bound."""
    timed = [p for p in props.properties if p.tree[0] == "timed"]
    signals = set().union(*(p.tree[1].signals for p in timed)) if timed else set()
    pos = positions(records, signals)
    end_t = max((r["t"] for r in records), default=0.0)
    rows = []
    for p in timed:
        worst, bad = _waits(pos, p.tree[1], end_t)
        rows.append({"id": p.id, "text": p.text, "bound_s": float(p.tree[1].bound),
                     "observed_worst_s": round(worst, 6), "violations": bad,
                     "holds": not bad})
    return {"ok": all(r["holds"] for r in rows), "properties": rows,
            "positions": len(pos), "checked": len(rows)}


def violations(res) -> list:
    """The waits beyond a bound as campaign violations (``check`` is the property's id)."""
    out = []
    for r in res["properties"]:
        for v in r["violations"]:
            to = "the end of the log" if v["to_s"] is None else f"{v['to_s']:g} s"
            out.append({"check": r["id"], "t": round(float(v["from_s"]), 4),
                        "message": f"waited {v['waited_s']:g} s from {v['from_s']:g} s to {to}, "
                                   f"beyond the verified bound of {r['bound_s']:g} s: a defect "
                                   f"of the model or of the plant"})
    return out


def describe(res) -> str:
    if not res["checked"]:
        return "timed check: the property file has no timed property"
    lines = []
    for r in res["properties"]:
        if r["holds"]:
            lines.append(f"  {r['id']}: longest wait {r['observed_worst_s']:g} s, within "
                         f"{r['bound_s']:g} s")
        else:
            v = r["violations"][0]
            to = "the end of the log" if v["to_s"] is None else f"{v['to_s']:g} s"
            lines.append(f"  {r['id']}: BOUND EXCEEDED: waited {v['waited_s']:g} s from "
                         f"{v['from_s']:g} s to {to} (bound {r['bound_s']:g} s; "
                         f"{len(r['violations'])} time(s)): a defect of the model or of the plant")
    head = ("timed check ok" if res["ok"] else "timed check FAILS") + \
        f": {res['checked']} timed properties on {res['positions']} positions"
    return "\n".join([head] + lines)
