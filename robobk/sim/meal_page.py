"""What a meal's ``summary.html`` shows besides its plots: the bites, the time in each
state of the net, the faults, and the links to the log and the summary.

Read from the run's own JSONL log (``summary["log"]``: the ``fire``, ``reject`` and ``plant``
records, which ``robobk replay`` reads too) and the state timeline; a log that is missing
or unreadable leaves the bites and faults empty and says so.

>>> f = meal_facts({"log": "/nonexistent/log.jsonl", "html": "/x/summary.html"},
...                [(0.0, "X0"), (1.5, "X1"), (4.0, "X0")], end_t=5.0)
>>> [(s["place"], s["seconds"]) for s in f["states"]], f["log_note"] is not None
([('X0', 1.5), ('X1', 2.5), ('X0', 1.0)], True)
"""

from __future__ import annotations

import json
import os
from pathlib import Path

__all__ = ["meal_facts"]

#: plant events that are faults (robobk.meal.FAULT_EVENTS, and a cancelled move is not one)
from ..meal import FAULT_EVENTS  # noqa: E402


def _records(path):
    out = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            try:
                r = json.loads(line)
            except ValueError:
                continue
            if r.get("kind") in ("fire", "reject", "plant", "start", "end"):
                out.append(r)
    return out


def _rel(path, base: Path) -> str:
    try:
        return os.path.relpath(path, base)
    except ValueError:                       # another drive (Windows)
        return str(path)


def meal_facts(summary: dict, timeline, end_t: float) -> dict:
    """``bites`` (one row a bite: its number, when it was delivered, the cycle from the
    scoop's start), ``states`` (one row a visit: place, entered, seconds), ``per_place``
    (total seconds by place), ``faults`` (plant faults, rejected events, place timeouts,
    safety violations), ``links`` (the log and summary.json, relative to the page) and
    ``log_note`` (why the log could not be read, or None)."""
    tl = list(timeline)
    states = []
    for k, (t, place) in enumerate(tl):
        t1 = tl[k + 1][0] if k + 1 < len(tl) else end_t
        states.append({"place": place, "entered": round(t, 2), "seconds": round(t1 - t, 2)})
    per_place: dict[str, float] = {}
    for s in states:
        per_place[s["place"]] = round(per_place.get(s["place"], 0.0) + s["seconds"], 2)
    page_dir = Path(summary.get("html") or ".").parent
    links, note, bites, faults = [], None, [], []
    log = summary.get("log")
    records = []
    if log:
        try:
            records = _records(log)
            links.append(("the JSONL log (robobk replay LOG --audit)", _rel(log, page_dir)))
        except OSError as exc:
            note = f"the log {log} could not be read ({exc.strerror or exc})"
    else:
        note = "this run kept no log"
    links.append(("summary.json (every figure of this page)", "summary.json"))
    scoop_t = None
    for r in records:
        ev = r.get("event") or {}
        data = ev.get("data") or {}
        if r["kind"] == "fire":
            to = next(iter(r.get("marking") or {}), None)
            if to == "X3":
                scoop_t = r["t"]
            if "bite" in data:
                bites.append({"bite": data["bite"], "t": round(r["t"], 2),
                              "cycle_s": None if scoop_t is None else round(r["t"] - scoop_t, 2),
                              "by": data.get("by", ""), "load_g": data.get("held_g", data.get("load_g"))})
            src = str(ev.get("source", ""))
            if src.startswith("timeout:"):
                faults.append({"t": round(r["t"], 2), "what": f"{src.split(':', 1)[1]} timed out",
                               "detail": f"after {data.get('after_s')} s"})
        elif r["kind"] == "reject":
            faults.append({"t": round(r["t"], 2), "what": f"event {ev.get('signal')} rejected",
                           "detail": f"{r.get('reason')} (from {ev.get('source')})"})
        elif r["kind"] == "plant" and r.get("name") in FAULT_EVENTS:
            faults.append({"t": round(r["t"], 2), "what": r["name"],
                           "detail": ", ".join(f"{k}={v}" for k, v in (r.get("data") or {}).items())})
    for v in summary.get("violations") or ():
        faults.append({"t": v.get("t"), "what": f"{v.get('property')} violated",
                       "detail": f"in {v.get('place')}: {v.get('message')}"})
    return {"bites": bites, "states": states, "per_place": per_place, "faults": faults,
            "links": links, "log_note": note}
