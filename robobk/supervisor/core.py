"""The supervisor: executes a Petri net loaded from data against a plant.

The net is the single source of truth.  An event (a signal with a source)
fires the one transition it labels if the current marking enables it; an
event the marking does not enable is rejected and logged, never fired; an
event that enables more than one transition is ambiguous, rejected, and the
robot is stopped (an ambiguous net must be mended, not guessed at).

Each place binds by name (its ``action`` in the net file, or an override in
the configuration) to an :class:`Action`.  Entering a place starts its
action; leaving it cancels the action.  A place's timeout (from the net file
or the configuration) offers its signal after so many seconds in the place.
The emergency label (``u8``) pre-empts every queued event, and firing it
also calls ``plant.estop()`` directly, whatever the bound action does.

After every firing the marking is checked against the net's P-invariants; a
marking off an invariant makes the supervisor force the emergency marking
(the common output of the emergency transitions), stop the plant and refuse
every further event (the emergency marking: the output most ``u8`` transitions share).
So does an emergency event the marking does not enable
anywhere but in the emergency marking itself (a net missing a ``u8`` arc): the
robot is stopped whatever the net says.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("lamp", [Place("off"), Place("on"), Place("stop")],
...           [Transition("t_on", "go", ["off"], ["on"]),
...            Transition("t_off", "halt", ["on"], ["off"]),
...            Transition("e_off", "u8", ["off"], ["stop"]),
...            Transition("e_on", "u8", ["on"], ["stop"])], initial={"off": 1})
>>> sup = Supervisor(net, config=SupervisorConfig(strict_bindings=False))
>>> _ = sup.post("halt"); _ = sup.post("go"); _ = sup.post("u8")
>>> sup.process()
3
>>> sup.place, sup.fired, [r["event"]["signal"] for r in sup.rejected]
('stop', ['e_off'], ['halt', 'go'])
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path
from typing import Callable, Mapping

from ..errors import RobobkError
from .config import SupervisorConfig, TimeoutSpec
from petri.invariants import broken_invariants, p_invariant_basis
from .log import MemoryLog
from .queue import Event, EventQueue

__all__ = ["Supervisor", "Action", "ActionContext", "BindingError"]


class BindingError(RobobkError):
    """A place names an action the supervisor has no implementation for."""


class Action:
    """What the robot does while a place is marked.  Override what you need."""

    def start(self, ctx: "ActionContext") -> None:
        """The place was entered."""

    def tick(self, ctx: "ActionContext") -> None:
        """Called once per supervisor step while the place is marked."""

    def on_plant_event(self, ctx: "ActionContext", event) -> None:
        """A plant event arrived while the place is marked."""

    def cancel(self, ctx: "ActionContext") -> None:
        """The place was left: end cleanly (stop a move, release resources)."""


class ActionContext:
    """An action's handle on the world: the plant, the clock and ``emit``."""

    def __init__(self, supervisor: "Supervisor", place: str, action_name: str,
                 via: str | None = None):
        self.supervisor = supervisor
        self.place = place
        self.action_name = action_name
        #: the transition whose firing entered the place (None: the initial marking)
        self.via = via
        self.entered_at = supervisor.now()
        self.active = True
        self.state: dict = {}

    @property
    def plant(self):
        return self.supervisor.plant

    def now(self) -> float:
        return self.supervisor.now()

    def elapsed(self) -> float:
        """Seconds since the place was entered."""
        return self.now() - self.entered_at

    def emit(self, signal: str, **data) -> None:
        """Offer ``signal`` to the net (ignored once the place was left)."""
        if self.active:
            self.supervisor.post(signal, source=f"action:{self.place}", data=data)


@functools.lru_cache(maxsize=32)
def _invariant_basis(net) -> tuple:
    """The net's P-invariant basis, computed once per net structure (a campaign builds a
    supervisor per scenario; exact rational elimination is not free)."""
    return tuple(p_invariant_basis(net))


class Supervisor:
    """Run ``net`` on ``plant``.

    Parameters
    ----------
    net : petri.Net
    plant : robobk.plants.Plant or None
        ``None`` runs the net alone (replay, model tests).
    actions : mapping
        Action name → factory ``f() -> Action``.
    config : SupervisorConfig
    log : JsonlLog, MemoryLog or None
        Where records go (a :class:`MemoryLog` by default).
    meta : dict
        Free data for the log's start record (scenario, seed, ...).
    """

    def __init__(self, net, plant=None, actions: Mapping[str, Callable[[], Action]] | None = None,
                 config: SupervisorConfig | None = None, log=None, meta: dict | None = None):
        self.net = net
        self.plant = plant
        self.config = config or SupervisorConfig()
        self.log = log if log is not None else MemoryLog()
        self.queue = EventQueue(urgent={self.config.emergency_label})
        self._time = 0.0
        self._compile()
        self._bind(dict(actions or {}))
        self.basis = list(_invariant_basis(net))
        self.marking = tuple(net.initial_marking)
        self.halted = False
        self.fired: list[str] = []
        self.rejected: list[dict] = []
        self.plant_events: list = []
        self.visits: dict[str, int] = {p: 0 for p in net.place_names}
        self._active: dict[str, tuple[Action, ActionContext]] = {}
        self._timers: dict[str, tuple[float, TimeoutSpec]] = {}
        self._listeners: list[Callable] = []
        #: a :class:`~robobk.supervisor.Watchdog` kicked at every step (started at the first)
        self.watchdog = None
        src = getattr(net, "source", None)
        digest = None
        if src and Path(src).is_file():
            digest = hashlib.sha256(Path(src).read_bytes()).hexdigest()
        self.log.write("start", self.now(), net=net.name, net_file=src, net_sha256=digest,
                       places=list(net.place_names), invariants=[list(y) for y in self.basis],
                       emergency_label=self.config.emergency_label,
                       bindings=self.bindings, marking=self.marking_dict(), meta=meta or {})
        for i, k in enumerate(self.marking):
            if k:
                self._enter(net.place_names[i])

    # ------------------------------------------------------------------ setup
    def _compile(self):
        # one firing rule: the net's compiled rule (petri.firing.Rule), by transition index
        net = self.net
        self._rule = net.rule
        self._by_label: dict[str, list[tuple]] = {}
        for i, t in enumerate(net.transitions):
            self._by_label.setdefault(t.signal, []).append((t.name, t.signal, i))
        em = self._by_label.get(self.config.emergency_label, [])
        outs = [self._rule.outputs[rec[2]] for rec in em]
        # the stop's marking: the output the emergency transitions share -- all of them, or
        # more than half (the feeding net's u8 out of the hold place X9 keeps X9's memory of
        # the pause, which the others' from_X8 stands for when nothing is to be remembered)
        best = max(set(outs), key=outs.count) if outs else None
        self.emergency_marking = None
        # the places every stop marks (the feeding net's X8): a marking with all of them is
        # a stop already, whatever memory it keeps, and a further e-stop leaves it as it is
        common = set.intersection(*(set(i for i, _ in o) for o in outs)) if outs else set()
        self._stop_places = tuple(sorted(common))
        if best is not None and 2 * outs.count(best) > len(outs):
            m = [0] * len(net.places)
            for i, w in best:
                m[i] += w
            self.emergency_marking = tuple(m)

    def _bind(self, actions):
        self.bindings: dict[str, str | None] = {}
        self._factories: dict[str, Callable[[], Action]] = {}
        named = [p.name for p in self.net.places if self.config.bindings.get(p.name, p.action)]
        # memories: the places without an action, where others have one (see ``place``)
        self._memory = frozenset(i for i, p in enumerate(self.net.places)
                                 if named and p.name not in named)
        self._via = None
        for p in self.net.places:
            name = self.config.bindings.get(p.name, p.action)
            if name is None:
                self.bindings[p.name] = None
                continue
            if name not in actions:
                if self.config.strict_bindings:
                    have = ", ".join(sorted(actions)) or "none"
                    raise BindingError(
                        f"place {p.name!r} binds to action {name!r}: expected one of the "
                        f"supervisor's actions ({have}), found no implementation")
                self.bindings[p.name] = None
                continue
            self.bindings[p.name] = name
            self._factories[p.name] = actions[name]
        for p in self.config.timeouts:
            if p not in self.net.place_index:
                raise BindingError(f"timeout for place {p!r}: expected a place of net "
                                   f"{self.net.name!r}, found no such place")

    # ------------------------------------------------------------------ state
    def now(self) -> float:
        """Plant time (or the supervisor's own step clock without a plant)."""
        return self.plant.now() if self.plant is not None else self._time

    def marking_dict(self, m=None) -> dict[str, int]:
        return self.net.marking_dict(self.marking if m is None else m)

    @property
    def place(self) -> str:
        """The marked place(s), as ``"X3"`` or ``"a + b"``.  A place with no action (in the
        net or the configuration's bindings) is a memory, such as the feeding net's
        ``from_X5`` (where the hold place was entered from): it is left out while a place
        with an action is marked, so ``"X9"`` is the state whatever it remembers."""
        return self.place_of(self.marking)

    def place_of(self, m) -> str:
        """:attr:`place` for the marking ``m`` (a tuple, or a dict as in the log's records)."""
        if isinstance(m, Mapping):
            m = self.net.marking(m)
        if self._memory and any(k for i, k in enumerate(m) if i in self._memory):
            kept = [0 if i in self._memory else k for i, k in enumerate(m)]
            if any(kept):
                return self.net.format_marking(kept)
        return self.net.format_marking(m)

    def add_listener(self, fn: Callable[[str, dict], None]) -> None:
        """Call ``fn(kind, record)`` after each firing, rejection or forced marking."""
        self._listeners.append(fn)

    def snapshot(self) -> dict:
        return self.plant.snapshot() if self.plant is not None else {}

    # ------------------------------------------------------------------ events
    def post(self, signal: str, source: str = "user", data=None) -> Event:
        """Queue an event (thread-safe).  The emergency label jumps the queue."""
        return self.queue.put(signal, source, data)

    def enabled_for(self, signal: str, m=None) -> list[str]:
        """Transitions labelled ``signal`` enabled in ``m`` (default: the current marking)."""
        m = self.marking if m is None else m
        return [rec[0] for rec in self._by_label.get(signal, ()) if self._enabled(rec, m)]

    def _enabled(self, rec, m) -> bool:
        return self._rule.is_enabled(m, rec[2])

    def process(self) -> int:
        """Handle every queued event (urgent first); returns how many."""
        n = 0
        while True:
            ev = self.queue.get()
            if ev is None:
                return n
            self.handle(ev)
            n += 1

    def handle(self, ev: Event) -> dict:
        """Fire the transition ``ev`` labels, or reject it; returns the log record."""
        evd = {"signal": ev.signal, "source": ev.source, "seq": ev.seq, "data": dict(ev.data)}
        if self.halted:
            return self._reject(evd, "halted")
        cands = [rec for rec in self._by_label.get(ev.signal, ()) if self._enabled(rec, self.marking)]
        if not cands:
            rec = self._reject(evd, "not enabled")
            if (ev.signal == self.config.emergency_label and self.emergency_marking is not None
                    and self.marking != self.emergency_marking and not self._stopped()):
                # an e-stop the net cannot take (a net without u8 here) still stops the robot
                self._force(reason="emergency not enabled", broken=[])
            return rec
        if len(cands) > 1:
            rec = self._reject(evd, "ambiguous", candidates=[c[0] for c in cands])
            self.post(self.config.emergency_label, source="supervisor:ambiguous")
            return rec
        return self._fire(cands[0], evd)

    def _stopped(self) -> bool:
        """Whether the marking is a stop already: every place a stop marks holds a token."""
        return bool(self._stop_places) and all(self.marking[i] > 0 for i in self._stop_places)

    def _reject(self, evd, reason, **extra) -> dict:
        rec = self.log.write("reject", self.now(), event=evd, reason=reason,
                             marking=self.marking_dict(), plant=self.snapshot(), **extra)
        self.rejected.append(rec)
        for fn in self._listeners:
            fn("reject", rec)
        return rec

    def _fire(self, trec, evd) -> dict:
        name, signal, t = trec
        old = self.marking
        new = self._rule.fire(old, t)
        self.marking = new
        self.fired.append(name)
        if signal == self.config.emergency_label and self.plant is not None:
            self.plant.estop()
        self._via = name
        self._transition_actions(old, new)
        self._via = None
        rec = self.log.write("fire", self.now(), event=evd, transition=name,
                             marking=self.marking_dict(), plant=self.snapshot())
        for fn in self._listeners:
            fn("fire", rec)
        if self.config.check_invariants:
            self.check_invariants()
        return rec

    # ------------------------------------------------------------------ invariants
    def check_invariants(self) -> bool:
        """Check the marking; on a broken invariant force the emergency marking."""
        broken = broken_invariants(self.net, self.marking, self.basis)
        if not broken:
            return True
        self._force(reason="invariant", broken=[{"invariant": list(y), "found": f, "expected": e}
                                                for y, f, e in broken])
        return False

    def _force(self, reason: str, broken: list) -> None:
        """Stop the plant, force the emergency marking and refuse every further event."""
        before = self.marking
        for p in list(self._active):
            self._leave(p)
        self._timers.clear()
        if self.plant is not None:
            self.plant.estop()
        if self.emergency_marking is not None:
            self.marking = self.emergency_marking
        self.halted = True
        rec = self.log.write("forced", self.now(), reason=reason, broken=broken,
                             marking_before=self.net.marking_dict(before),
                             marking=self.marking_dict(), plant=self.snapshot())
        for fn in self._listeners:
            fn("forced", rec)
        for i, k in enumerate(self.marking):
            if k:
                self._enter(self.net.place_names[i])

    def inject_marking(self, marking) -> bool:
        """Fault injection: overwrite the marking as a memory fault would, then check it.

        Returns whether the marking passed the invariant check.
        """
        self.marking = self.net.marking(marking)
        return self.check_invariants()

    # ------------------------------------------------------------------ actions
    def _transition_actions(self, old, new):
        names = self.net.place_names
        for i, (a, b) in enumerate(zip(old, new)):
            if a and not b:
                self._leave(names[i])
        for i, (a, b) in enumerate(zip(old, new)):
            if b and not a:
                self._enter(names[i])

    def _enter(self, place):
        self.visits[place] += 1
        spec = self.config.timeouts.get(place)
        if spec is None:
            to = self.net.place(place).timeout
            spec = TimeoutSpec(to.seconds, to.signal) if to is not None else None
        if spec is not None:
            self._timers[place] = (self.now() + spec.seconds, spec)
        factory = self._factories.get(place)
        if factory is None or self.plant is None:
            return
        ctx = ActionContext(self, place, self.bindings[place], via=self._via)
        action = factory()
        self._active[place] = (action, ctx)
        self._call(place, action.start, ctx)

    def _leave(self, place):
        self._timers.pop(place, None)
        entry = self._active.pop(place, None)
        if entry is None:
            return
        action, ctx = entry
        ctx.active = False
        self._call(place, action.cancel, ctx)

    def _call(self, place, fn, *args):
        try:
            fn(*args)
        except Exception as exc:  # an action's failure stops the robot, it never kills the loop
            self.log.write("action_error", self.now(), place=place, error=f"{type(exc).__name__}: {exc}")
            self.post(self.config.emergency_label, source=f"action_error:{place}",
                      data={"error": str(exc)})

    # ------------------------------------------------------------------ the loop
    def step(self, dt: float | None = None) -> None:
        """One control period: let plant time pass, route its events, run timers and actions."""
        dt = self.config.period_s if dt is None else dt
        wd = self.watchdog
        if wd is not None:
            if not wd.started:
                wd.start()
            wd.kick()
        if self.plant is not None:
            self.plant.advance(dt)
            events = self.plant.events()
        else:
            self._time += dt
            events = ()
        for ev in events:
            self.plant_events.append(ev)
            self.log.write("plant", self.now(), name=ev.name, time=ev.time, data=dict(ev.data))
            sig = self.config.event_signals.get(ev.name)
            if sig:
                self.post(sig, source=f"plant:{ev.name}", data=dict(ev.data))
            # an emergency (this event's or another thread's) is handled before any action
            # may react to a plant event, e.g. by starting its next move
            self._preempt()
            for place, (action, ctx) in list(self._active.items()):
                if ctx.active:
                    self._call(place, action.on_plant_event, ctx, ev)
        self.process()
        now = self.now()
        for place, (deadline, spec) in list(self._timers.items()):
            if now >= deadline - 1e-12:
                del self._timers[place]
                self.post(spec.signal, source=f"timeout:{place}", data={"after_s": spec.seconds})
        self.process()
        for place, (action, ctx) in list(self._active.items()):
            self._preempt()
            if ctx.active:
                self._call(place, action.tick, ctx)
        self.process()

    def _preempt(self) -> None:
        if self.queue.urgent_pending():
            self.process()

    def run(self, until: Callable[["Supervisor"], bool], max_time: float, dt: float | None = None,
            on_step: Callable[["Supervisor"], None] | None = None) -> bool:
        """Step until ``until(self)`` holds or plant time passes ``max_time``; returns ``until``'s verdict."""
        self.process()
        while not until(self):
            if self.now() >= max_time:
                return False
            self.step(dt)
            if on_step is not None:
                on_step(self)
        return True

    def close(self) -> None:
        """Stop the watchdog, cancel every action and write the end record."""
        if self.watchdog is not None:
            self.watchdog.stop()
        for p in list(self._active):
            self._leave(p)
        self.log.write("end", self.now(), marking=self.marking_dict(), fired=len(self.fired),
                       rejected=len(self.rejected), halted=self.halted, plant=self.snapshot())
        self.log.close()
