"""The feeding net in time: its intervals from the supervisor's configuration, and the timed
properties checked on it (``docs/verification.md``, "Timed verification").

Where each transition's static interval comes from (:func:`intervals`):

- a transition leaving a place ``p`` whose timeout (the configuration's ``supervisor.timeouts``,
  else the net's own ``timeout``) offers the transition's signal gets ``[0, s + period]``: the
  supervisor's timer expires at the first control step at least ``s`` after the entry and the
  signal is taken in that step (``period_s``); the lower bound 0 because the same signal may
  also come from the person or the plant at any time before;
- every other transition (a person's command, a plant's report: motion done, food found,
  face centred) gets ``[0, ∞)``: nothing bounds when the person acts, and the motion places'
  upper bounds are their timeouts;
- a signal used as an atom of a timed formula (``u8``: "a stop was pressed") becomes a pending
  request handled within one period (:func:`petri.timed.with_requests`), pre-emptive when it is
  the configuration's ``emergency_label`` (it pre-empts every queued event).

Widening an interval only adds behaviours (a lower ``eft`` relaxes a firing condition, a higher
``lft`` an urgency), so a bound proved here holds for every timing within these intervals.
"""

from __future__ import annotations

import time
from pathlib import Path

from petri.errors import NetFileError, PetriError
from petri.tctl import check_response, to_text
from petri.timed import fmt_time, from_net, time_value, with_requests

__all__ = ["intervals", "timed_model", "check_timed", "timing_source"]


def timing_source(props, override=None):
    """The supervisor configuration the timed properties are checked under: ``override``
    (``robobk verify --config``), else the property file's ``timing.config`` (relative to the
    property file), else None (the net's own timeouts, no control period)."""
    if override:
        return str(override)
    t = getattr(props, "timing", None) or {}
    cfg = t.get("config")
    if cfg is not None and not Path(cfg).is_file():
        raise NetFileError(getattr(props, "file", None), t.get("where"),
                           "an existing supervisor configuration file under timing.config",
                           f"no file {cfg!r}")
    return cfg


def _config(path):
    if path is None:
        return None
    from robobk.supervisor import load_config

    return load_config(path)


def intervals(net, config=None) -> tuple[dict, list]:
    """``({transition: (eft, lft, origin)}, rows)``: the intervals of :mod:`petri.timed` and
    one report row per place timeout (``place``, ``seconds``, ``signal``, ``source``,
    ``transitions``)."""
    period = time_value(config.period_s) if config is not None else time_value(0)
    timeouts = {}
    for p in net.places:
        if p.timeout is not None:
            timeouts[p.name] = (p.timeout.seconds, p.timeout.signal, "the net")
    for name, spec in (config.timeouts.items() if config is not None else ()):
        if name not in net.place_index:
            raise NetFileError(None, f"supervisor.timeouts.{name}",
                               f"a place of net {net.name!r}", f"unknown place {name!r}")
        timeouts[name] = (spec.seconds, spec.signal, "the configuration")
    out, rows = {}, []
    for place, (secs, sig, src) in sorted(timeouts.items(), key=lambda kv: net.place_index[kv[0]]):
        lft = time_value(secs) + period
        ts = [t.name for t in net.transitions
              if t.signal == sig and any(p == place for p, _ in t.inputs)]
        for t in ts:
            out[t] = (0, lft, f"{place} timeout {fmt_time(time_value(secs))} s ({src}) "
                              f"+ one period {fmt_time(period)} s")
        rows.append({"place": place, "seconds": secs, "signal": sig, "source": src,
                     "lft_s": float(lft), "transitions": ts})
    return out, rows


def timed_model(net, config=None, signals=()):
    """The time Petri net checked: ``net`` with :func:`intervals` and a request for each
    signal of ``signals`` (handled within one control period)."""
    iv, rows = intervals(net, config)
    tpn = from_net(net, iv)
    period = config.period_s if config is not None else 0
    emergency = config.emergency_label if config is not None else None
    for s in sorted(signals):
        tpn = with_requests(tpn, s, period, preemptive=(s == emergency))
    return tpn, rows


def check_timed(net, props, config_path=None, max_classes: int = 500_000) -> tuple[list, dict]:
    """Check every timed property of ``props``: ``(rows, summary)``, a row per property as in
    ``report.json`` (``timed`` holds the result of :class:`petri.tctl.ResponseResult`)."""
    timed = [p for p in (props.properties if props else ()) if p.tree[0] == "timed"]
    if not timed:
        return [], {}
    config = _config(config_path)
    rows = []
    summary = {"config": config_path, "period_s": config.period_s if config else None,
               "emergency_label": config.emergency_label if config else None}
    for p in timed:
        prop = p.tree[1]
        t0 = time.perf_counter()
        try:
            tpn, trows = timed_model(net, config, prop.signals)
        except PetriError as exc:
            raise NetFileError(getattr(props, "file", None), f"property {p.id}",
                               "a timed formula whose signals the net can take as requests",
                               str(exc)) from None
        r = check_response(tpn, prop, max_classes)
        j = r.to_json(tpn)
        row = {"id": p.id, "text": p.text, "formula": to_text(prop), "holds": r.holds,
               "kind": None if r.holds else "timed counterexample",
               "trace": [s["transition"] for s in j["trace"]],
               "times": [s["time_s"] for s in j["trace"]],
               "markings": j["markings"], "loop_start": None, "timed": j,
               "seconds": time.perf_counter() - t0}
        rows.append(row)
        summary.setdefault("timeouts", trows)
        summary.setdefault("intervals", {t.name: [fmt_time(t.eft), fmt_time(t.lft), t.origin]
                                         for t in tpn.transitions})
    return rows, summary
