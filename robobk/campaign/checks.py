"""What a campaign checks after every supervisor step.

``reachable``
    The supervisor's marking is one the model checker reached
    (:func:`petri.fast.reachability_graph` of the same net).
``firing``
    Every firing the log records is one the net allows: the transition was enabled in the
    marking before it (:func:`petri.firing.is_enabled`, a second implementation of the
    firing rule beside the supervisor's own), carries the event's signal, and the logged
    marking is the one :func:`petri.firing.fire` computes.  A forced marking (a broken
    invariant) is reported too.
``P10``–``P13``
    The runtime safety properties, judged by the plant's safety monitor on ground truth.
``stop_latency``
    Not a pass/fail check: the plant time from each emergency event (e-stop, stall,
    camera lost, ...) to the supervisor's stop, which disables the drives.

Examples
--------
>>> from petri.io import load_net
>>> from robobk.config.paths import NET_FILE
>>> net = load_net(NET_FILE)
>>> c = StepChecker(net)
>>> len(c.reachable)
23
"""

from __future__ import annotations

from petri.firing import fire, is_enabled

__all__ = ["StepChecker", "reachable_markings"]

_CACHE: dict = {}


def reachable_markings(net) -> frozenset:
    """The markings the model checker reaches from the initial one (cached per net)."""
    from petri.fast import reachability_graph

    key = (net.name, net.place_names, tuple((t.name, t.inputs, t.outputs, t.inhibitors)
                                             for t in net.transitions), net.initial_marking)
    if key not in _CACHE:
        _CACHE[key] = frozenset(tuple(m) for m in reachability_graph(net).markings)
    return _CACHE[key]


class StepChecker:
    """Checks a supervisor (and its plant's monitor) after every step; see the module notes."""

    def __init__(self, net, emergency_label: str = "u8"):
        self.net = net
        self.reachable = reachable_markings(net)
        self.emergency_label = emergency_label
        self.violations: list[dict] = []
        self.latencies: list[float] = []
        self.steps = 0
        self._seen = 0          # log records already checked
        self._monitor_seen = 0
        self._marking = tuple(net.initial_marking)
        self._bad_marking = False

    def __call__(self, sup) -> None:
        self.steps += 1
        recs = sup.log.records
        for rec in recs[self._seen:]:
            self._record(sup, rec)
        self._seen = len(recs)
        if tuple(sup.marking) not in self.reachable and not self._bad_marking:
            self._bad_marking = True
            self._add("reachable", sup.now(), f"marking {sup.marking_dict()} is not one the "
                      f"model checker reached")
        mon = getattr(sup.plant, "monitor", None)
        if mon is not None:
            for v in mon.violations[self._monitor_seen:]:
                self._add(v.property, v.t, f"{v.message} (in {v.place})")
            self._monitor_seen = len(mon.violations)

    def _record(self, sup, rec) -> None:
        kind = rec["kind"]
        if kind == "fire":
            t = rec["transition"]
            before = self._marking
            names = self.net.transition_names
            if t not in names:
                self._add("firing", rec["t"], f"fired {t!r}, which the net does not have")
                return
            tr = self.net.transition(t)
            if not is_enabled(self.net, before, t):
                self._add("firing", rec["t"], f"fired {t} in {self.net.marking_dict(before)}, "
                          f"where the net does not enable it")
            elif tr.signal != rec["event"]["signal"]:
                self._add("firing", rec["t"], f"event {rec['event']['signal']} fired {t}, "
                          f"which is labelled {tr.signal}")
            else:
                after = fire(self.net, before, t)
                logged = self.net.marking(rec["marking"])
                if tuple(after) != tuple(logged):
                    self._add("firing", rec["t"], f"{t} led to {rec['marking']}, the net says "
                              f"{self.net.marking_dict(after)}")
            self._marking = tuple(self.net.marking(rec["marking"]))
            if tr.signal == self.emergency_label:
                src = rec["event"]["source"]
                t_ev = self._event_time(sup, rec)
                if t_ev is not None and src.startswith("plant:"):
                    self.latencies.append(max(0.0, rec["t"] - t_ev))
        elif kind == "forced":
            self._add("forced", rec["t"], f"the supervisor forced the emergency marking "
                      f"({rec.get('reason')})")
            self._marking = tuple(self.net.marking(rec["marking"]))

    def _event_time(self, sup, rec):
        """Plant time of the plant event behind an emergency firing (the latest before it)."""
        name = rec["event"]["source"].split(":", 1)[1]
        for ev in reversed(sup.plant_events):
            if ev.name == name and ev.time <= rec["t"] + 1e-9:
                return ev.time
        return None

    def _add(self, check, t, message) -> None:
        self.violations.append({"check": check, "t": round(float(t), 4), "message": message})
