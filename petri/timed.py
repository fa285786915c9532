"""Time Petri nets (Merlin's static intervals) and their state-class graph (Berthomieu–Diaz).

A :class:`TimePetriNet` is a P/T net (weights, inhibitor arcs) whose transitions carry a
static interval ``[eft, lft]`` (``lft`` may be ``None``: ∞).  Semantics (strong, single
server): a transition's clock starts when it becomes enabled and restarts when it is newly
enabled; it may fire once its clock is in ``[eft, lft]``, and time may not pass beyond the
``lft`` of any enabled transition.  A transition stays enabled through a firing of another
(it is *persistent*) when it is enabled before, in the intermediate marking ``M − Pre(t)``
and after; otherwise it is newly enabled (also when it fired itself).

A **state class** is a marking and a *firing domain*: the possible times to fire, from the
class's entry, of the enabled transitions, a set of difference constraints kept as a
canonical difference-bound matrix (``D[i][j]`` bounds ``θ_i − θ_j``; index 0 is the
constant 0; ``None`` is ∞).  Firing ``t`` from ``(M, D)`` is possible when ``D ∧ θ_t ≤ θ_u``
(every enabled ``u``) is not empty; the successor domain shifts the persistent variables by
``θ_t`` and gives the newly enabled ones their static interval (Berthomieu & Diaz 1991, the
construction TINA uses).  The graph preserves the markings and the firing sequences of the
net exactly and is finite for a bounded net.

Times are :class:`fractions.Fraction`: a bound written ``30.02`` is exactly 3002/100.  The
firing domains count in integer multiples of the net's time ``unit`` (1 / the least common
multiple of every bound's denominator: 1/100 s for the feeding net), so the matrices hold
Python ints, exact and some ten times faster than fractions.

Extra *clocks* (variables that never fire and constrain nothing, shifted like the others)
let an observer measure time along the graph (:mod:`petri.tctl`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace
from fractions import Fraction
from math import lcm

from petri.errors import PetriError, StateSpaceLimit

__all__ = ["TimedTransition", "TimePetriNet", "StateClass", "StateClassGraph", "from_net",
           "time_value", "initial_class", "successors", "state_class_graph", "replay_timed",
           "TimedReplayError", "fmt_time", "with_requests", "close"]


def time_value(x) -> Fraction:
    """An exact time from an int, a float (through its shortest decimal text), a string or a
    Fraction: ``time_value(30.02) == Fraction(3002, 100)``."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, bool):
        raise PetriError(f"a time must be a number, found {x!r}")
    if isinstance(x, int):
        return Fraction(x)
    if isinstance(x, float):
        return Fraction(repr(x))
    return Fraction(str(x))


def fmt_time(x) -> str:
    """A time as short decimal text (``∞`` for ``None``)."""
    if x is None:
        return "∞"
    x = Fraction(x)
    if x.denominator == 1:
        return str(x.numerator)
    f = float(x)
    s = f"{f:.6f}".rstrip("0").rstrip(".")
    return s if Fraction(s) == x else f"{s}…"


@dataclass(frozen=True)
class TimedTransition:
    """A transition with arcs by place index and a static interval (``lft`` ``None``: ∞)."""

    name: str
    label: str
    pre: tuple            # ((place index, weight), ...)
    post: tuple
    inhibit: tuple = ()   # ((place index, weight), ...): enabled while the place holds < weight
    eft: Fraction = Fraction(0)
    lft: Fraction | None = None
    origin: str = ""      # where the interval comes from (for reports)


@dataclass(frozen=True)
class TimePetriNet:
    name: str
    places: tuple
    transitions: tuple
    initial: tuple
    capacities: tuple = ()
    unit: Fraction | None = None   # the domains' time unit (default: from the bounds)

    def __post_init__(self):
        for t in self.transitions:
            if t.eft < 0 or (t.lft is not None and t.lft < t.eft):
                raise PetriError(f"transition {t.name!r}: interval [{fmt_time(t.eft)}, "
                                 f"{fmt_time(t.lft)}] is not 0 <= eft <= lft")
        if self.unit is None:
            dens = [x.denominator for t in self.transitions for x in (t.eft, t.lft)
                    if x is not None]
            object.__setattr__(self, "unit", Fraction(1, lcm(1, *dens)))
        for t in self.transitions:
            for x in (t.eft, t.lft):
                if x is not None and (x / self.unit).denominator != 1:
                    raise PetriError(f"transition {t.name!r}: bound {fmt_time(x)} is not a "
                                     f"multiple of the time unit {fmt_time(self.unit)}")

    def units(self, x):
        """A time in the domains' integer unit (None stays ∞); raises PetriError when ``x``
        is not a multiple of the unit."""
        if x is None:
            return None
        q = Fraction(x) / self.unit
        if q.denominator != 1:
            raise PetriError(f"time {fmt_time(x)} is not a multiple of the unit {fmt_time(self.unit)}")
        return q.numerator

    def seconds(self, u):
        """A domain bound back in time (None stays ∞)."""
        return None if u is None else u * self.unit

    def with_unit_for(self, *times) -> "TimePetriNet":
        """The same net with a unit that divides ``times`` as well."""
        den = lcm(self.unit.denominator, *(Fraction(x).denominator for x in times))
        return self if den == self.unit.denominator else replace(self, unit=Fraction(1, den))

    @property
    def place_index(self):
        return {p: i for i, p in enumerate(self.places)}

    def enabled(self, m, k: int) -> bool:
        t = self.transitions[k]
        if not (all(m[p] >= w for p, w in t.pre) and all(m[p] < w for p, w in t.inhibit)):
            return False
        if self.capacities:                  # a full output place blocks (as petri.firing)
            after = list(m)
            for p, w in t.pre:
                after[p] -= w
            for p, w in t.post:
                after[p] += w
            return all(c is None or after[i] <= c for i, c in enumerate(self.capacities))
        return True

    def enabled_set(self, m) -> tuple:
        return tuple(k for k in range(len(self.transitions)) if self.enabled(m, k))

    def fire(self, m, k: int) -> tuple:
        t = self.transitions[k]
        out = list(m)
        for p, w in t.pre:
            out[p] -= w
        inter = tuple(out)
        for p, w in t.post:
            out[p] += w
        return inter, tuple(out)

    def persistent(self, m, inter, new, fired: int, k: int) -> bool:
        return k != fired and self.enabled(m, k) and self.enabled(inter, k) and self.enabled(new, k)

    def step(self, m, k: int, since: dict, now):
        """Fire ``k`` from ``m`` where ``since`` maps each enabled transition to when (a time, or
        a step number) it was enabled: ``(new marking, new since)``, the persistent transitions
        keeping theirs and the newly enabled ones getting ``now``."""
        inter, new = self.fire(m, k)
        out = {u: (s if self.persistent(m, inter, new, k, u) else now)
               for u, s in since.items() if self.enabled(new, u)}
        for u in self.enabled_set(new):
            out.setdefault(u, now)
        return new, out

    def value(self, m):
        """``value(kind, name)`` for :func:`petri.tctl.holds_at` at marking ``m``: a place's
        tokens, or whether a signal's request (place ``NAME?``) is pending."""
        idx = self.place_index

        def value(kind, name):
            if kind == "place":
                return m[idx[name]]
            i = idx.get(f"{name}?")
            return bool(i is not None and m[i])
        return value

    def marking_dict(self, m) -> dict:
        return {p: v for p, v in zip(self.places, m) if v}


def from_net(net, intervals=None, name=None) -> TimePetriNet:
    """The time Petri net of ``net`` with ``intervals`` (transition name → ``(eft, lft)`` or
    ``(eft, lft, origin)``; a transition not named gets ``[0, ∞)``)."""
    idx = net.place_index
    intervals = dict(intervals or {})
    unknown = sorted(set(intervals) - set(net.transition_names))
    if unknown:
        raise PetriError(f"interval for {unknown[0]!r}: not a transition of net {net.name!r}")
    ts = []
    for t in net.transitions:
        iv = intervals.get(t.name, (0, None, "no bound: [0, ∞)"))
        eft, lft = time_value(iv[0]), None if iv[1] is None else time_value(iv[1])
        origin = iv[2] if len(iv) > 2 else ""
        ts.append(TimedTransition(t.name, t.signal,
                                  tuple((idx[p], w) for p, w in t.inputs),
                                  tuple((idx[p], w) for p, w in t.outputs),
                                  tuple((idx[p], w) for p, w in t.inhibitors), eft, lft, origin))
    caps = tuple(p.capacity for p in net.places)
    return TimePetriNet(name or net.name, tuple(net.place_names), tuple(ts),
                        tuple(net.initial_marking), caps if any(c is not None for c in caps) else ())


def with_requests(tpn: TimePetriNet, signal: str, latency, *, preemptive: bool) -> TimePetriNet:
    """Add a pending request for ``signal``: a place ``signal?``, a transition ``press:signal``
    (any time, ``[0, ∞)``, while no request is pending), and for each transition ``t`` labelled
    ``signal`` a copy ``t@request`` that consumes the request, with interval ``[0, latency]``
    (the supervisor handles an event within ``latency`` of its occurrence).  A request that no
    transition can take is dropped within ``latency`` (``drop:signal``: the supervisor rejects
    it), which needs each such transition to have a single input place of weight 1.
    ``preemptive``: while a request is pending no other transition of the net fires (the
    emergency signal pre-empts every queued event).  The original transitions stay (the
    signal may come from other sources too), so the behaviours only grow."""
    lat = time_value(latency)
    rp = len(tpn.places)
    labelled = [t for t in tpn.transitions if t.label == signal]
    if not labelled:
        raise PetriError(f"no transition is labelled {signal!r}")
    drop_inh = []
    for t in labelled:
        if len(t.pre) != 1 or t.pre[0][1] != 1:
            raise PetriError(f"a request for {signal!r} needs each transition labelled so to have "
                             f"one input place of weight 1; {t.name!r} has {len(t.pre)}")
        drop_inh.append((t.pre[0][0], 1))
    ts = []
    for t in tpn.transitions:
        if preemptive:
            t = TimedTransition(t.name, t.label, t.pre, t.post, t.inhibit + ((rp, 1),),
                                t.eft, t.lft, t.origin)
        ts.append(t)
    origin = f"request for {signal}: handled within {fmt_time(lat)}"
    for t in labelled:
        ts.append(TimedTransition(f"{t.name}@request", t.label, t.pre + ((rp, 1),), t.post, (),
                                  Fraction(0), lat, origin))
    ts.append(TimedTransition(f"press:{signal}", f"press:{signal}", (), ((rp, 1),), ((rp, 1),),
                              Fraction(0), None, f"{signal} may occur at any time"))
    ts.append(TimedTransition(f"drop:{signal}", f"drop:{signal}", ((rp, 1),), (),
                              tuple(sorted(set(drop_inh))), Fraction(0), lat,
                              f"a {signal} nothing takes is rejected within {fmt_time(lat)}"))
    caps = tpn.capacities + (None,) if tpn.capacities else ()
    return TimePetriNet(tpn.name, tpn.places + (f"{signal}?",), tuple(ts), tpn.initial + (0,), caps,
                        None)


# ---------------------------------------------------------------- difference-bound matrices
def close(d):
    """Canonical form of a DBM in place (Floyd–Warshall); ``None`` when it is empty."""
    n = len(d)
    for k in range(n):
        dk = d[k]
        for i in range(n):
            dik = d[i][k]
            if dik is None:
                continue
            di = d[i]
            for j in range(n):
                dkj = dk[j]
                if dkj is not None:
                    v = dik + dkj
                    if di[j] is None or v < di[j]:
                        di[j] = v
        if d[k][k] is not None and d[k][k] < 0:
            return None
    for i in range(n):
        if d[i][i] is not None and d[i][i] < 0:
            return None
    return d


@dataclass(frozen=True)
class StateClass:
    """A marking, the variables of its firing domain (transition indices, then clock names as
    strings) and the canonical DBM over them (row/column 0 is the constant 0), in the net's
    time unit (:meth:`TimePetriNet.seconds` converts a bound back)."""

    marking: tuple
    vars: tuple
    dbm: tuple

    def bound(self, i, j):
        return self.dbm[i][j]


def _static(tpn, vars_):
    n = len(vars_) + 1
    d = [[None] * n for _ in range(n)]
    for i in range(n):
        d[i][i] = 0
    for i, v in enumerate(vars_, 1):
        t = tpn.transitions[v]
        d[i][0] = tpn.units(t.lft)
        d[0][i] = -tpn.units(t.eft)
    return d


def _freeze(m, vars_, d) -> StateClass:
    return StateClass(tuple(m), tuple(vars_), tuple(tuple(r) for r in d))


def initial_class(tpn: TimePetriNet) -> StateClass:
    m = tpn.initial
    vars_ = tpn.enabled_set(m)
    d = close(_static(tpn, vars_))
    return _freeze(m, vars_, d)


def _fire_dbm(cls: StateClass, pos: int):
    """The domain ``D ∧ θ_f ≤ θ_u`` (every transition variable ``u``), closed, or None."""
    d = [list(r) for r in cls.dbm]
    f = pos + 1
    for j, v in enumerate(cls.vars, 1):
        if j != f and not isinstance(v, str):
            if d[f][j] is None or d[f][j] > 0:
                d[f][j] = 0
    return close(d)


def successors(tpn: TimePetriNet, cls: StateClass, add_clock=None):
    """``(transition index, successor class)`` for every transition firable from ``cls``.

    ``add_clock(marking) -> (name, value) | None`` may add a clock (a variable that never
    fires) valued exactly ``value`` in the successor, when it is not already there; the
    clocks already in the class are shifted like the persistent transitions.  A clock is
    removed when ``add_clock`` returns ``("-" + name, None)``."""
    out = []
    for pos, k in enumerate(cls.vars):
        if isinstance(k, str):
            continue
        d = _fire_dbm(cls, pos)
        if d is None:
            continue
        f = pos + 1
        inter, new = tpn.fire(cls.marking, k)
        keep = [(i, v) for i, v in enumerate(cls.vars, 1)
                if isinstance(v, str) or tpn.persistent(cls.marking, inter, new, k, v)]
        en = tpn.enabled_set(new)
        kept_t = {v for _, v in keep if not isinstance(v, str)}
        fresh = [v for v in en if v not in kept_t]
        clock = add_clock(new) if add_clock else None
        if clock is not None and clock[0].startswith("-"):
            keep = [(i, v) for i, v in keep if v != clock[0][1:]]
            clock = None
        if clock is not None and any(v == clock[0] for _, v in keep):
            clock = None
        tvars = sorted([(v, i) for i, v in keep if not isinstance(v, str)] +
                       [(v, None) for v in fresh])
        cvars = [(v, i) for i, v in keep if isinstance(v, str)]
        if clock is not None:
            cvars.append((clock[0], None))
        order = tvars + sorted(cvars)
        n = len(order) + 1
        nd = [[None] * n for _ in range(n)]
        for a in range(n):
            nd[a][a] = 0
        for a, (va, ia) in enumerate(order, 1):
            if ia is not None:
                nd[a][0] = d[ia][f]
                nd[0][a] = d[f][ia]
                for b, (vb, ib) in enumerate(order, 1):
                    if ib is not None and b != a:
                        nd[a][b] = d[ia][ib]
            elif isinstance(va, str):
                val = tpn.units(time_value(clock[1]))
                nd[a][0], nd[0][a] = val, -val
            else:
                t = tpn.transitions[va]
                nd[a][0], nd[0][a] = tpn.units(t.lft), -tpn.units(t.eft)
        nd = close(nd)
        assert nd is not None, "a successor domain of a non-empty firing domain is not empty"
        out.append((k, _freeze(new, [v for v, _ in order], nd)))
    return out


@dataclass
class StateClassGraph:
    tpn: TimePetriNet
    classes: list = field(default_factory=list)
    edges: list = field(default_factory=list)      # (source, transition index, target)
    parent: list = field(default_factory=list)     # (source, transition index) or None

    @property
    def markings(self) -> set:
        return {c.marking for c in self.classes}

    def path(self, i: int) -> list:
        """Transition indices along the BFS tree from the initial class to class ``i``."""
        out = []
        while self.parent[i] is not None:
            i, k = self.parent[i]
            out.append(k)
        return out[::-1]


def state_class_graph(tpn: TimePetriNet, max_classes: int = 200_000) -> StateClassGraph:
    """The state-class graph, breadth first (raises StateSpaceLimit beyond ``max_classes``)."""
    g = StateClassGraph(tpn)
    c0 = initial_class(tpn)
    index = {c0: 0}
    g.classes.append(c0)
    g.parent.append(None)
    q = deque([0])
    while q:
        i = q.popleft()
        for k, c in successors(tpn, g.classes[i]):
            j = index.get(c)
            if j is None:
                if len(g.classes) >= max_classes:
                    raise StateSpaceLimit(max_classes, len(g.classes))
                j = index[c] = len(g.classes)
                g.classes.append(c)
                g.parent.append((i, k))
                q.append(j)
            g.edges.append((i, k, j))
    return g


# ---------------------------------------------------------------- concrete timed runs
class TimedReplayError(PetriError):
    """A timed firing sequence that the net's semantics do not allow."""


def replay_timed(tpn: TimePetriNet, steps, until=None) -> list:
    """Replay ``steps`` (``(transition name, absolute time)`` pairs) from the initial marking
    with concrete clocks, then let time pass to ``until`` (if given).  Returns the markings
    (initial first).  Raises TimedReplayError naming the first step that is not allowed: a
    transition not enabled, fired before its ``eft``, time going back, or time passing beyond
    an enabled transition's ``lft``."""
    names = {t.name: k for k, t in enumerate(tpn.transitions)}
    m = tpn.initial
    since = {k: Fraction(0) for k in tpn.enabled_set(m)}
    now = Fraction(0)
    out = [m]

    def advance(to, what):
        if to < now:
            raise TimedReplayError(f"{what}: time goes back from {fmt_time(now)} to {fmt_time(to)}")
        for k, s in since.items():
            lft = tpn.transitions[k].lft
            if lft is not None and to - s > lft:
                raise TimedReplayError(f"{what}: at {fmt_time(to)} {tpn.transitions[k].name!r} "
                                       f"(enabled since {fmt_time(s)}) is past its lft {fmt_time(lft)}")

    for i, (name, at) in enumerate(steps, 1):
        at = time_value(at)
        k = names.get(name)
        if k is None:
            raise TimedReplayError(f"step {i}: no transition {name!r}")
        advance(at, f"step {i} ({name})")
        now = at
        if k not in since:
            raise TimedReplayError(f"step {i}: {name!r} is not enabled")
        t = tpn.transitions[k]
        if now - since[k] < t.eft:
            raise TimedReplayError(f"step {i}: {name!r} fired {fmt_time(now - since[k])} after "
                                   f"its enabling, before its eft {fmt_time(t.eft)}")
        m, since = tpn.step(m, k, since, now)
        out.append(m)
    if until is not None:
        advance(time_value(until), "the final delay")
    return out
