"""Bounded response in time: ``AG (φ -> AF[0,b] ψ)`` on a time Petri net's state classes.

The TCTL subset (``docs/properties-format.md``, "Timed properties"):

    AG (φ -> AF[0,b] ψ)        also written  AG (φ -> AF<=b ψ)

with ``b`` a non-negative decimal (seconds) and φ, ψ state formulas: place names (the place
holds a token), signal names (a request for that signal is pending: the signal occurred and
the net has not yet taken or rejected it; see :func:`petri.timed.with_requests`), ``true``,
``false``, ``!``, ``&``, ``|``, ``->`` and parentheses.

Meaning: along every run, at every position (the initial marking and the marking after
every firing, zero-time ones included) where φ holds, ψ holds at that position or at a later
one reached at most ``b`` time units later.

**Algorithm** (exact for the time Petri net given).  A deterministic observer watches the run:
it is idle until a position satisfies φ ∧ ¬ψ, then *waits*, with a clock ``ρ`` set to ``b``
(the time left), until a position satisfies ψ, when it is idle again.  Watching only the first
φ of a waiting stretch suffices: a later φ has a later deadline and the same next ψ.  The
observer's clock is an extra variable of the firing domains (:func:`petri.timed.successors`),
shifted at each firing like a persistent transition, so the state-class graph of the net ×
observer is built exactly as the net's.  A class with the observer waiting **violates** the
property iff some state of it can let time pass beyond ``ρ`` before the next firing: with ``z``
the time of the next firing (``z ≤ θ_u`` for every enabled ``u``, time cannot pass an ``lft``),
iff ``max(z − ρ) > 0`` over the class's domain (∞ when nothing is enabled: time passes for
ever).  The firing domains are exact (every point is a reachable state's firing schedule), so
the verdict is exact, not an approximation.  When the property holds, the **worst-case response
time** is ``b + max(z − ρ)`` over the waiting classes (attained: the domains are closed).

A failure comes with a **timed counterexample**: the class path to a violating class, timed
by solving its difference constraints on absolute firing times (each firing within its
transition's interval from its enabling, never past an enabled transition's ``lft``) for the
schedule that waits longest, then replayed on the net with concrete clocks
(:func:`petri.timed.replay_timed`).
"""

from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass, field
from fractions import Fraction

from petri.ctlparse import CTLSyntaxError
from petri.errors import PetriError, StateSpaceLimit
from petri.timed import StateClass, close, fmt_time, initial_class, replay_timed, successors

__all__ = ["BoundedResponse", "is_timed", "parse_timed", "check_response", "ResponseResult",
           "holds_at", "signals_in", "places_in", "to_text"]

_TIMED = re.compile(r"AF\s*(?:\[\s*[0-9.]|<=)")
_SHAPE = re.compile(r"^\s*AG\s*\((?P<phi>.+?)->\s*AF\s*(?:\[\s*(?P<lo>[^,\]]*)\s*,\s*(?P<hi>[^\]]*)\]"
                    r"|<=\s*(?P<le>[0-9][0-9.]*))(?P<psi>.*)\)\s*$", re.S)
_NUM = re.compile(r"^[0-9]+(\.[0-9]+)?$")
_TOK = re.compile(r"\s*(?:(?P<id>[A-Za-z_][A-Za-z0-9_.]*)|(?P<op>->|=>|&&|\|\||[!~&|()]))")
OBS = "obs"
MAX_TEXT = 10_000        # characters of a timed formula
MAX_DEPTH = 100          # nesting of its state formulas


def is_timed(text: str) -> bool:
    """Whether ``text`` uses a time-bounded operator (``AF[0,b]``, ``AF<=b``)."""
    return bool(_TIMED.search(text))


@dataclass(frozen=True)
class BoundedResponse:
    """``AG (premise -> AF[0,bound] response)``; trees of state formulas."""

    premise: tuple
    response: tuple
    bound: Fraction

    @property
    def signals(self) -> frozenset:
        return signals_in(self.premise) | signals_in(self.response)


def _state_formula(text: str, places, signals, offset: int):
    toks = []
    pos = 0
    while pos < len(text):
        m = _TOK.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise CTLSyntaxError(f"unexpected {text[pos:pos + 10].strip()!r}", offset + pos + 1)
        kind = "id" if m.group("id") else "op"
        toks.append((kind, m.group(kind), offset + m.start(kind) + 1))
        pos = m.end()
    toks.append(("end", "", offset + len(text) + 1))
    i = 0
    depth = 0

    def peek():
        return toks[i]

    def take():
        nonlocal i
        i += 1
        return toks[i - 1]

    def imp():
        a = orr()
        if peek()[1] in ("->", "=>"):
            take()
            return ("imp", a, imp())
        return a

    def orr():
        a = andd()
        while peek()[1] in ("|", "||", "or"):
            take()
            a = ("or", a, andd())
        return a

    def andd():
        a = unary()
        while peek()[1] in ("&", "&&", "and"):
            take()
            a = ("and", a, unary())
        return a

    def unary():
        nonlocal depth
        kind, val, col = take()
        if val in ("!", "~", "not", "("):
            depth += 1
            if depth > MAX_DEPTH:
                raise CTLSyntaxError(f"a state formula nested at most {MAX_DEPTH} deep", col)
        if val in ("!", "~", "not"):
            f = ("not", unary())
            depth -= 1
            return f
        if val == "(":
            f = imp()
            if take()[1] != ")":
                raise CTLSyntaxError("expected ')'", col)
            depth -= 1
            return f
        if kind == "id" and val not in ("and", "or", "not"):
            if val in ("true", "false"):
                return (val,)
            if val in places:
                return ("place", val)
            if val in signals:
                return ("signal", val)
            raise CTLSyntaxError(f"unknown place or signal {val!r}", col)
        raise CTLSyntaxError(f"expected a place, a signal, '!' or '(', found {val or 'the end'!r}",
                             col)

    f = imp()
    if peek()[0] != "end":
        raise CTLSyntaxError(f"unexpected {peek()[1]!r}", peek()[2])
    return f


def parse_timed(text: str, places, signals) -> BoundedResponse:
    """Parse ``AG (φ -> AF[0,b] ψ)``; raises CTLSyntaxError naming what was expected."""
    if len(text) > MAX_TEXT:
        raise CTLSyntaxError(f"a timed formula of at most {MAX_TEXT:,} characters, found "
                             f"{len(text):,}")
    m = _SHAPE.match(text)
    if not m:
        raise CTLSyntaxError("a timed formula of the form AG (φ -> AF[0,b] ψ) or "
                             "AG (φ -> AF<=b ψ)")
    lo, hi = m.group("lo"), m.group("hi") if m.group("le") is None else m.group("le")
    if lo is not None and (not _NUM.match(lo.strip()) or Fraction(lo.strip()) != 0):
        raise CTLSyntaxError(f"a lower bound of 0 in AF[0,b] (only bounded response is "
                             f"supported), found {lo.strip()!r}")
    if not _NUM.match(hi.strip()):
        raise CTLSyntaxError(f"a bound b >= 0 written as a decimal number in seconds, found "
                             f"{hi.strip()!r}")
    bound = Fraction(hi.strip())
    if bound > 10 ** 6:
        raise CTLSyntaxError(f"a bound of at most 1000000 s, found {hi.strip()}")
    places, signals = set(places), set(signals)
    phi = _state_formula(m.group("phi"), places, signals, m.start("phi"))
    psi = _state_formula(m.group("psi"), places, signals, m.start("psi"))
    return BoundedResponse(phi, psi, bound)


def signals_in(f) -> frozenset:
    if f[0] == "signal":
        return frozenset([f[1]])
    return frozenset().union(*(signals_in(a) for a in f[1:] if isinstance(a, tuple)))


def places_in(f) -> frozenset:
    if f[0] == "place":
        return frozenset([f[1]])
    return frozenset().union(*(places_in(a) for a in f[1:] if isinstance(a, tuple)))


def _sf_text(f, top=True) -> str:
    op = f[0]
    if op in ("true", "false"):
        return op
    if op in ("place", "signal"):
        return f[1]
    if op == "not":
        return "!" + _sf_text(f[1], False)
    sym = {"and": " & ", "or": " | ", "imp": " -> "}[op]
    left = _sf_text(f[1], top=(op != "imp" and f[1][0] == op))   # a chain a | b | c stays flat
    s = left + sym + _sf_text(f[2], False)
    return s if top else f"({s})"


def to_text(p: BoundedResponse) -> str:
    return f"AG ({_sf_text(p.premise, False)} -> AF[0,{fmt_time(p.bound)}] {_sf_text(p.response, False)})"


def holds_at(f, value) -> bool:
    """Evaluate a state formula; ``value(kind, name)`` gives a place's tokens or whether a
    signal's request is pending."""
    op = f[0]
    if op == "true":
        return True
    if op == "false":
        return False
    if op in ("place", "signal"):
        return bool(value(op, f[1]))
    if op == "not":
        return not holds_at(f[1], value)
    if op == "and":
        return holds_at(f[1], value) and holds_at(f[2], value)
    if op == "or":
        return holds_at(f[1], value) or holds_at(f[2], value)
    return (not holds_at(f[1], value)) or holds_at(f[2], value)


@dataclass
class ResponseResult:
    holds: bool
    bound: Fraction
    worst: Fraction | None = None       # the worst-case response time (when it holds)
    triggered: bool = False             # some reachable position satisfies φ ∧ ¬ψ
    classes: int = 0
    steps: list = field(default_factory=list)   # counterexample: (transition, absolute time)
    start: int | None = None            # index into steps + 1 where the wait starts (0: initial)
    start_time: Fraction | None = None
    end_time: Fraction | None = None    # where time has passed beyond the bound, ψ not reached
    forever: bool = False               # time may pass for ever without ψ
    markings: list = field(default_factory=list)

    def to_json(self, tpn) -> dict:
        return {
            "holds": self.holds, "bound_s": float(self.bound),
            "worst_case_s": None if self.worst is None else float(self.worst),
            "worst_case": fmt_time(self.worst) if self.worst is not None else None,
            "triggered": self.triggered, "classes": self.classes,
            "trace": [{"transition": t, "time_s": float(at), "time": fmt_time(at)}
                      for t, at in self.steps],
            "wait_from_step": self.start,
            "wait_from_s": None if self.start_time is None else float(self.start_time),
            "end_s": None if self.end_time is None else float(self.end_time),
            "forever": self.forever,
            "markings": [tpn.marking_dict(m) for m in self.markings],
        }


def _with_clock(cls: StateClass, name, val) -> StateClass:
    """``cls`` with a clock valued ``val`` (in the net's unit)."""
    n = len(cls.vars) + 2
    d = [list(r) + [None] for r in cls.dbm] + [[None] * n]
    d[-1][-1] = 0
    d[-1][0], d[0][-1] = val, -val
    d = close(d)
    return StateClass(cls.marking, cls.vars + (name,), tuple(tuple(r) for r in d))


def _slack(cls: StateClass):
    """max(z − ρ) over the class, z the time of the next firing; None is ∞."""
    o = cls.vars.index(OBS) + 1
    n = len(cls.vars) + 2
    d = [list(r) + [None] for r in cls.dbm] + [[None] * n]
    z = n - 1
    d[z][z] = 0
    for j, v in enumerate(cls.vars, 1):
        if not isinstance(v, str):
            d[z][j] = 0
    d = close(d)
    return d[z][o]


def check_response(tpn, prop: BoundedResponse, max_classes: int = 500_000) -> ResponseResult:
    """Check ``prop`` on ``tpn`` (see the module's docstring); exact."""
    phi, psi, b = prop.premise, prop.response, prop.bound
    tpn = tpn.with_unit_for(b)

    def obs_update(m):
        v = tpn.value(m)
        if holds_at(psi, v):
            return ("-" + OBS, None)
        if holds_at(phi, v):
            return (OBS, b)
        return None

    c0 = initial_class(tpn)
    first = obs_update(c0.marking)
    if first is not None and not first[0].startswith("-"):
        c0 = _with_clock(c0, OBS, tpn.units(b))
    classes, parent, index = [c0], [None], {c0: 0}
    q = deque([0])
    res = ResponseResult(True, b)
    worst = None
    while q:
        i = q.popleft()
        c = classes[i]
        if OBS in c.vars:
            res.triggered = True
            s = _slack(c)
            if s is None or s > 0:
                res.holds, res.classes = False, len(classes)
                path = []
                while parent[i] is not None:
                    i, k = parent[i]
                    path.append(k)
                _time_counterexample(tpn, prop, path[::-1], res)
                return res
            worst = s if worst is None or s > worst else worst
        for k, nc in successors(tpn, c, obs_update):
            if nc not in index:
                if len(classes) >= max_classes:
                    raise StateSpaceLimit(max_classes, len(classes))
                index[nc] = len(classes)
                classes.append(nc)
                parent.append((i, k))
                q.append(index[nc])
    res.classes = len(classes)
    res.worst = Fraction(0) if worst is None else b + tpn.seconds(worst)
    return res


def _time_counterexample(tpn, prop, path, res: ResponseResult) -> None:
    """Time the firing sequence ``path`` so that, after it, time passes beyond the bound
    without ψ; fills ``res.steps``, ``start``, ``end_time``; replays it with concrete clocks."""
    n = len(path)
    v = n + 2                     # τ_0 = 0 is index 0; τ_1..τ_n; τ_end = n + 1
    d = [[None] * v for _ in range(v)]
    for i in range(v):
        d[i][i] = Fraction(0)

    def le(i, j, c):              # τ_i − τ_j ≤ c
        if d[i][j] is None or c < d[i][j]:
            d[i][j] = c

    m = tpn.initial
    since = {k: 0 for k in tpn.enabled_set(m)}
    start = None
    val = tpn.value(m)
    if holds_at(prop.premise, val) and not holds_at(prop.response, val):
        start = 0
    markings = [m]
    for step, k in enumerate(path, 1):
        le(step - 1, step, Fraction(0))
        for u, e in since.items():
            if tpn.transitions[u].lft is not None:
                le(step, e, tpn.transitions[u].lft)
        le(since[k], step, -tpn.transitions[k].eft)
        m, since = tpn.step(m, k, since, step)
        markings.append(m)
        val = tpn.value(m)
        if holds_at(prop.response, val):
            start = None
        elif start is None and holds_at(prop.premise, val):
            start = step
    end = n + 1
    le(n, end, Fraction(0))
    for u, e in since.items():
        if tpn.transitions[u].lft is not None:
            le(end, e, tpn.transitions[u].lft)
    if start is None or close(d) is None:
        raise PetriError("internal error: the violating class path has no timed run")
    longest = d[end][start]
    if longest is not None and longest <= prop.bound:
        raise PetriError("internal error: the violating class path does not exceed the bound")
    res.forever = longest is None
    target = prop.bound + max(Fraction(1), prop.bound) if longest is None else longest
    d[end][start], d[start][end] = target, -target
    if close(d) is None:
        raise PetriError("internal error: the longest wait is not attainable")
    times = [-d[0][i] for i in range(v)]
    res.steps = [(tpn.transitions[k].name, times[i]) for i, k in enumerate(path, 1)]
    res.start, res.start_time, res.end_time = start, times[start], times[end]
    res.markings = replay_timed(tpn, res.steps, until=res.end_time)
