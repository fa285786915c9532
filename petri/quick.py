"""``robobk check``'s summary, in plain Python for small nets and compiled for large ones.

The compiled engine (:mod:`petri.summary`) explores millions of states per
second, but a process that uses it first imports numpy and numba and loads
its kernels from the cache: about a second before the first state.  Most
nets users check have a few dozen states, so :func:`summarise` first runs
the plain search here, which needs neither numpy nor numba, and hands over
to the compiled engine only when the net has more than
:data:`PLAIN_MAX_STATES` states (the plain work done until then is lost:
the threshold is where that loss equals the compiled engine's start-up, see
``docs/benchmarks.md``).  Both give the same answers (tested against each
other in ``tests/petri/test_quick.py``): the same states, edges, place
bounds, largest marking, dead transitions, deadlocks in breadth-first order
and the same shortest trace to each (the parent of a state is the first
state, in breadth-first order, with a successor equal to it, by its first
such transition), and the same pumping sequence for an unbounded net.

The plain search packs a marking into one Python int, a field of ``w`` bits
per place.  Whether a transition is enabled depends on each place's count
alone (enough tokens, fewer than an inhibitor's weight, room under the
capacity), so per group of places one table lookup gives the transitions
the group disables, as a bitmask; a state's enabled set is the complement
of the or of a few lookups.  Firing adds one int (outputs minus inputs).
A count that would no longer fit its field is also a table entry: the
search then restarts with that field twice as wide (beyond
:data:`petri.packing.MAX_WIDTH` bits it hands over to the compiled engine,
which reports it).  The unboundedness test is the one of
:mod:`petri.statespace` (a marking strictly covering one of its ancestors).

Examples
--------
>>> from petri.examples import philosophers
>>> s = summarise(philosophers(5))
>>> s.engine, s.states, s.edges, len(s.deadlocks), len(s.deadlocks[0][1])
('plain', 243, 945, 2, 5)
"""

from __future__ import annotations

import time
from bisect import bisect_right

from .errors import StateSpaceLimit, Unbounded
from .net import Net

__all__ = ["Summary", "summarise", "plain_summary", "PLAIN_MAX_STATES"]

#: States the plain search explores before it hands over to the compiled engine.
PLAIN_MAX_STATES = 60_000
#: Largest field, in bits, of the compiled engine (:data:`petri.packing.MAX_WIDTH`).
_MAX_WIDTH = 48
#: Bits of the packed marking one table lookup covers; its table is made from tables of
#: at most _SUB_BITS bits.
_CHUNK_BITS = 12
_SUB_BITS = 6
#: Above this many bits of marking the tables are filled as values occur.
_EAGER_BITS = 128


class Summary:
    """What ``robobk check`` reports about a bounded net.

    ``layout``: the compiled engine's packing (:class:`petri.packing.Layout`), ``None`` for the
    plain search; ``deadlocks``: (marking tuple, trace as transition names) in breadth-first
    order; ``place_bounds``: per place, in place order; ``fired``: per transition, whether it
    fires somewhere; ``engine``: ``"plain"``, or the compiled engine's ``"set"`` or ``"graph"``.
    (A plain class: :mod:`dataclasses` costs a small check more than its search.)
    """

    __slots__ = ("net", "layout", "states", "edges", "depth", "deadlocks", "place_bounds",
                 "max_tokens", "fired", "seconds", "peak_bytes", "engine")

    def __init__(self, net: Net, layout, states: int, edges: int, depth: int, deadlocks: list,
                 place_bounds: list, max_tokens: int, fired, seconds: float, peak_bytes: int,
                 engine: str):
        self.net, self.layout, self.states, self.edges = net, layout, states, edges
        self.depth, self.deadlocks, self.place_bounds = depth, deadlocks, place_bounds
        self.max_tokens, self.fired, self.seconds = max_tokens, fired, seconds
        self.peak_bytes, self.engine = peak_bytes, engine

    def __repr__(self):
        return (f"Summary(net={self.net!r}, engine={self.engine!r}, states={self.states}, "
                f"edges={self.edges}, deadlocks={len(self.deadlocks)})")

    def dead_transitions(self) -> list[str]:
        """Transitions that fire in no reachable marking."""
        return [t.name for t, f in zip(self.net.transitions, self.fired) if not f]


def summarise(net: Net, max_states: int | None = None, progress: bool | None = None, *,
              engine: str = "auto") -> Summary:
    """Explore ``net`` once and answer ``robobk check``'s questions.

    ``engine``: ``"auto"`` (the plain search up to :data:`PLAIN_MAX_STATES`
    states, then the compiled one), ``"plain"`` or ``"compiled"``.

    Raises :class:`~petri.errors.StateSpaceLimit` beyond ``max_states`` states
    and :class:`~petri.errors.Unbounded` for a net shown unbounded.
    """
    if engine not in ("auto", "plain", "compiled"):
        raise ValueError(f"engine must be 'auto', 'plain' or 'compiled', not {engine!r}")
    if max_states is not None and max_states < 1:
        raise ValueError("max_states must be positive")
    if engine != "compiled":
        s = plain_summary(net, max_states, None if engine == "plain" else PLAIN_MAX_STATES)
        if s is not None:
            return s
    from .summary import summarise as compiled

    return compiled(net, max_states, progress)


class _Overflow(Exception):
    def __init__(self, place: int):
        self.place = place


def plain_summary(net: Net, max_states: int | None = None,
                  give_up: int | None = None) -> Summary | None:
    """The plain search; ``None`` once it finds more than ``give_up`` states
    (or a count wider than the compiled engine's fields)."""
    t0 = time.perf_counter()
    m0 = net.initial_marking
    widths = [max(1, k.bit_length(), (p.capacity or 0).bit_length())
              for k, p in zip(m0, net.places)]
    while True:
        try:
            return _search(net, widths, max_states, give_up, t0)
        except _Overflow as exc:
            if widths[exc.place] >= _MAX_WIDTH:
                return None
            widths[exc.place] = min(_MAX_WIDTH, 2 * widths[exc.place])


def _conditions(net: Net) -> list[list]:
    """Per place: ``(transition, kind, k)`` for every way its count bears on a transition:
    ``"pre"`` needs ``x >= k``, ``"inh"`` needs ``x < k``, ``"cap"`` needs ``x <= k``
    (room under the capacity), ``"add"`` adds ``k`` tokens (may overflow the field)."""
    rule = net.rule
    out = [[] for _ in net.places]
    for t in range(len(net.transitions)):
        for i, k in rule.inputs[t]:
            out[i].append((t, "pre", k))
        for i, k in rule.inhibitors[t]:
            out[i].append((t, "inh", k))
        for i, cap, d in rule.capacity_checks[t]:
            out[i].append((t, "cap", cap - d))
        for i, d in rule.delta[t]:
            if d > 0:
                out[i].append((t, "add", d))
    return out


def _place_masks(conds, w: int, shift_ovf: int):
    """For a place with a ``w``-bit field and its :func:`_conditions`: the breakpoints
    ``b`` (sorted) and the mask for each region of counts ``x``
    (``masks[bisect_right(b, x)]``): the bits of the transitions ``x`` tokens disable
    and, shifted by ``shift_ovf``, those whose firing would overflow the field."""
    top = (1 << w) - 1
    cut = {"pre": 0, "inh": 0, "cap": 1}
    points = {(top - k + 1) if kind == "add" else k + cut[kind] for _, kind, k in conds}
    bps = sorted(b for b in points if 0 < b <= top)
    masks = []
    for x in [0] + bps:
        mk = 0
        for t, kind, k in conds:
            if (kind == "pre" and x < k) or (kind == "inh" and x >= k) or (kind == "cap" and x > k):
                mk |= 1 << t
            elif kind == "add" and x > top - k:
                mk |= 1 << (t + shift_ovf)
        masks.append(mk)
    return bps, masks


class _Lazy(dict):
    """``chunk value -> mask`` made the first time the value occurs, from the tables of the
    chunk's parts (for nets with many places, whose whole tables would cost more to make
    than the few values a search meets)."""

    def __init__(self, parts):
        super().__init__()
        self.parts = parts  # (shift in the chunk, its mask, its table)

    def __missing__(self, v):
        mk = 0
        for s, k, tab in self.parts:
            mk |= tab[(v >> s) & k]
        self[v] = mk
        return mk


def _table(chunk, widths, offsets, base):
    """The list ``value -> mask`` of fields ``chunk`` (``(place, breakpoints, masks)``),
    the value read from bit ``base`` on."""
    rows = [(0, 0)]
    for p, bps, masks in chunk:
        s = offsets[p] - base
        rows = [(i | (x << s), mk | masks[bisect_right(bps, x)])
                for i, mk in rows for x in range(1 << widths[p])]
    top = offsets[chunk[-1][0]] + widths[chunk[-1][0]] - base
    tab = [0] * (1 << top)
    for i, mk in rows:
        tab[i] = mk
    return tab


def _enabled_function(net: Net, widths, offsets):
    """``f(m)``: the or of the masks of every place's count in packed marking ``m``
    (bits ``0..T-1``: disabled transitions; ``T..2T-1``: firings that overflow)."""
    T = len(net.transitions)
    env = {"bisect_right": bisect_right}
    terms = []
    chunk, cbits = [], 0

    lazy = sum(widths) > _EAGER_BITS

    def flush():
        nonlocal chunk, cbits
        if not chunk:
            return
        base = offsets[chunk[0][0]]
        parts, sub = [], []
        for f in chunk + [None]:  # parts of at most _SUB_BITS bits
            if f is None or (sub and offsets[f[0]] + widths[f[0]] - offsets[sub[0][0]] > _SUB_BITS):
                b = offsets[sub[0][0]]
                parts.append((b - base, _table(sub, widths, offsets, b)))
                sub = []
            if f is not None:
                sub.append(f)
        if lazy and len(parts) > 1:
            tab = _Lazy([(s, len(t) - 1, t) for s, t in parts])
        else:  # the whole table, combined from its parts
            tab = parts[0][1]
            for _, part in parts[1:]:
                tab = [x | y for y in part for x in tab]
        name = f"t{len(env)}"
        env[name] = tab
        terms.append(f"{name}[(m >> {base}) & {(1 << cbits) - 1}]" if base else
                     f"{name}[m & {(1 << cbits) - 1}]")
        chunk, cbits = [], 0

    for p, conds in enumerate(_conditions(net)):
        bps, masks = _place_masks(conds, widths[p], T)
        if not any(masks):
            flush()
            continue
        bits = widths[p]
        if bits > _CHUNK_BITS:  # too wide for a table: a binary search over its breakpoints
            flush()
            b, k = f"b{len(env)}", f"k{len(env)}"
            env[b], env[k] = bps, masks
            terms.append(f"{k}[bisect_right({b}, (m >> {offsets[p]}) & {(1 << widths[p]) - 1})]")
            continue
        if cbits + bits > _CHUNK_BITS:
            flush()
        chunk.append((p, bps, masks))
        cbits = offsets[p] + bits - offsets[chunk[0][0]]
    flush()
    return eval("lambda m: " + (" | ".join(terms) or "0"), env)  # noqa: S307 - built from ints


class _Pairs(dict):
    """``v -> ((t, delta[t]), ...)`` for the transitions ``lo..lo+15`` whose bits are set in
    the 16-bit value ``v``, each entry made the first time that value occurs."""

    def __init__(self, lo, pairs):
        super().__init__()
        self.lo, self.pairs = lo, pairs

    def __missing__(self, v):
        out = self[v] = tuple(self.pairs[self.lo + b] for b in range(16) if v >> b & 1)
        return out


def _firings_function(T: int, delta):
    """``f(en)``: the pairs ``(t, delta[t])`` of the transitions set in bitmask ``en``,
    in index order (one lookup per 16 bits of ``en``)."""
    env, terms = {}, []
    pairs = [(t, delta[t]) for t in range(T)] + [None] * 16
    for lo in range(0, T, 16):
        env[f"d{lo}"] = _Pairs(lo, pairs)
        terms.append(f"d{lo}[(en >> {lo}) & 65535]" if lo else "d0[en & 65535]")
    return eval("lambda en: " + (" + ".join(terms) or "()"), env)  # noqa: S307 - built from ints


def _search(net, widths, max_states, give_up, t0):
    P, T = len(net.places), len(net.transitions)
    rule = net.rule
    offsets, o = [], 0
    for w in widths:
        offsets.append(o)
        o += w
    full = (1 << T) - 1
    delta = [sum(d << offsets[i] for i, d in rule.delta[t]) for t in range(T)]
    dsum = [sum(d for _, d in rule.delta[t]) for t in range(T)]
    disabled = _enabled_function(net, widths, offsets)
    firings = _firings_function(T, delta)
    pairs = [(t, delta[t]) for t in range(T)]
    # Covering an ancestor proves unboundedness where enabling is monotone (no capacities, no
    # inhibitors).  Below a hand-over threshold the test waits: a search that ends within it
    # found finitely many states, so no marking covers an ancestor strictly, and one that does
    # not end leaves the verdict to the compiled engine; only a search stopped by
    # ``max_states`` looks for a pumping sequence, which would have come first.
    monotone = not (net.has_capacities or net.has_inhibitors)
    on_the_fly = monotone and give_up is None

    m0 = net.initial_marking
    start = sum(k << offsets[p] for p, k in enumerate(m0))
    states, parent, ptrans, totals, minsum = [start], [-1], [-1], [sum(m0)], [sum(m0)]
    index = {start: 0}
    stop = min(x for x in (max_states, give_up, float("inf")) if x is not None)
    deads, fired, edges, depth, level_end = [], 0, 0, 0, 1
    add_state, add_parent, add_trans = states.append, parent.append, ptrans.append
    n = 1  # len(states)
    for i, m in enumerate(states):  # the list grows as it is read: breadth first
        if i == level_end:
            depth += 1
            level_end = n
        acc = disabled(m)
        en = full & ~acc
        if (acc >> T) & en:
            _overflowing(net, (acc >> T) & en, m, widths, offsets)
        if not en:
            deads.append(i)
            continue
        fired |= en
        k = en.bit_count()
        edges += k
        if k > 3:
            out = firings(en)
        else:  # few enabled: their bits one by one cost less than a lookup per byte
            out = []
            while en:
                low = en & -en
                out.append(pairs[low.bit_length() - 1])
                en ^= low
        for t, d in out:
            m2 = m + d
            if m2 in index:
                continue
            j = n
            if j >= stop:
                if max_states is not None and j >= max_states:
                    if monotone and not on_the_fly:
                        _find_pumping(net, states, parent, ptrans, _totals(states, widths, offsets),
                                      widths, offsets)
                    raise StateSpaceLimit(max_states, j + 1)
                return None
            index[m2] = j
            add_state(m2)
            add_parent(i)
            add_trans(t)
            n += 1
            if on_the_fly:
                tot = totals[i] + dsum[t]
                totals.append(tot)
                low_sum = minsum[i]
                minsum.append(tot if tot < low_sum else low_sum)
                if tot > low_sum:
                    _check_pumping(net, states, parent, ptrans, j, widths, offsets)
    names = net.transition_names

    def unpack(m):
        return tuple((m >> offsets[p]) & ((1 << widths[p]) - 1) for p in range(P))

    def trace(s):
        out = []
        while s > 0:
            out.append(names[ptrans[s]])
            s = parent[s]
        return out[::-1]

    every = 0
    for m in states:
        every |= m
    bounds = []
    for p in range(P):
        mask = (1 << widths[p]) - 1
        top = (every >> offsets[p]) & mask
        if top > 1:
            top = max((m >> offsets[p]) & mask for m in states)
        bounds.append(top)
    dls = [(unpack(states[d]), trace(d)) for d in deads]
    peak = 8 * len(states) * (4 + sum(widths) // 60)
    if not on_the_fly:
        totals = _totals(states, widths, offsets)
    return Summary(net, None, len(states), edges, depth, dls, bounds, max(totals),
                   [bool(fired >> t & 1) for t in range(T)], time.perf_counter() - t0, peak,
                   "plain")


def _overflowing(net, ovf, m, widths, offsets):
    """Raise :class:`_Overflow` naming the place the first overflowing firing overfills."""
    t = (ovf & -ovf).bit_length() - 1
    for i, d in net.rule.delta[t]:
        if d > 0 and ((m >> offsets[i]) & ((1 << widths[i]) - 1)) + d >= 1 << widths[i]:
            raise _Overflow(i)
    raise AssertionError("an overflow bit with no overflowing place")  # pragma: no cover


def _totals(states, widths, offsets):
    """The number of tokens of each packed marking (its bit count when every field is one bit:
    the fields are packed without gaps)."""
    if all(w == 1 for w in widths):
        return [m.bit_count() for m in states]
    fields = [(o, (1 << w) - 1) for o, w in zip(offsets, widths)]
    return [sum((m >> o) & k for o, k in fields) for m in states]


def _find_pumping(net, states, parent, ptrans, totals, widths, offsets):
    """The pumping test of every stored state, in breadth-first order (the order in which
    the search would have made it)."""
    minsum = [totals[0]]
    for d in range(1, len(states)):
        low = minsum[parent[d]]
        minsum.append(min(low, totals[d]))
        if totals[d] > low:
            _check_pumping(net, states, parent, ptrans, d, widths, offsets)


def _check_pumping(net, states, parent, ptrans, d, widths, offsets):
    """Raise :class:`Unbounded` when state ``d`` strictly covers one of its ancestors."""
    m = states[d]
    fields = [(o, (1 << w) - 1) for o, w in zip(offsets, widths)]
    ones = all(w == 1 for w in widths)  # then "m covers a" is "a has no bit m lacks"
    mine = [(m >> o) & k for o, k in fields]
    a = parent[d]
    while a >= 0:
        am = states[a]
        if m != am and (not am & ~m if ones else
                        all(x >= (am >> o) & k for x, (o, k) in zip(mine, fields))):
            grow = [net.place_names[p] for p, (o, k) in enumerate(fields)
                    if mine[p] > (am >> o) & k]
            names, out, s = net.transition_names, [], d
            while s > 0:
                out.append(names[ptrans[s]])
                s = parent[s]
            raise Unbounded(grow, out[::-1])
        a = parent[a]
