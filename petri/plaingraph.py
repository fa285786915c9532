"""The reachability graph of a small net in plain Python (``robobk verify``, the bundle check).

:func:`petri.fast.reachability_graph` explores millions of states per second, but a
process that uses it, with the compiled CTL and SCC kernels, first imports numpy, numba
and scipy and loads the kernels: about three seconds of CPU before the first state.  The
nets users verify have a few dozen states, so :func:`plain_graph` builds the same graph
with Python ints (the packed markings and enabling tables of :mod:`petri.quick`) and hands
over (returns ``None``) once it finds more than :data:`PLAIN_MAX_STATES` states.

:class:`PlainGraph` answers what :class:`petri.fast.ReachabilityGraph` answers for
:func:`petri.ctl.check`, :func:`behaviour` and the verification report, with the same
numbering: states in breadth-first order, each state's edges in transition order, the
parent of a state the first state (by its first transition) reaching it.  So the two
engines give the same verdicts, traces and counterexample lengths
(``tests/petri/test_plaingraph.py`` compares them on the shipped and the MCC nets).

Examples
--------
>>> from petri.examples import mutex_net
>>> g = plain_graph(mutex_net())
>>> g.num_states, g.num_edges, g.deadlocks()
(3, 4, [])
>>> b = behaviour(g)
>>> b["live"], b["reversible"], b["safe"]
(True, True, True)
"""

from __future__ import annotations

import time

from .net import Net
from .quick import _MAX_WIDTH, _enabled_function, _firings_function, _Overflow, _overflowing

__all__ = ["PlainGraph", "plain_graph", "behaviour", "PLAIN_MAX_STATES"]

#: States the plain graph explores before it hands over to the compiled engine: the graph,
#: the behaviour and a property file's CTL checks on it in plain Python cost about the
#: compiled engine's start-up there (``docs/benchmarks.md``, start-up).
PLAIN_MAX_STATES = 20_000


class PlainGraph:
    """A reachability graph as Python lists (the interface of
    :class:`petri.fast.ReachabilityGraph` that the checks read).

    ``states``: packed markings (Python ints) in breadth-first order; ``pred``, ``pred_t``:
    parent state and transition; ``offsets``, ``dst``, ``trans``: the edges in CSR form.
    """

    engine = "plain"

    def __init__(self, net, states, widths, shifts, pred, pred_t, offsets, dst, trans, deads,
                 fired, seconds):
        self.net, self.states, self.widths, self.shifts = net, states, widths, shifts
        self.pred, self.pred_t = pred, pred_t
        self.offsets, self.dst, self.trans = offsets, dst, trans
        self.deads, self.fired, self.seconds = deads, fired, seconds
        self.num_edges = len(dst)
        self._cache = {}

    @property
    def num_states(self) -> int:
        return len(self.states)

    def __len__(self):
        return len(self.states)

    def marking(self, i: int) -> tuple:
        m = self.states[i]
        return tuple((m >> o) & ((1 << w) - 1) for o, w in zip(self.shifts, self.widths))

    @property
    def markings(self) -> list[tuple]:
        if "markings" not in self._cache:
            self._cache["markings"] = [self.marking(i) for i in range(len(self.states))]
        return self._cache["markings"]

    def tokens(self, place: str) -> list[int]:
        """Token count of ``place`` in every state."""
        p = self.net.place_index[place]
        o, k = self.shifts[p], (1 << self.widths[p]) - 1
        return [(m >> o) & k for m in self.states]

    def index_of(self, marking) -> int | None:
        m = self.net.marking(marking)
        try:
            return self.markings.index(m)
        except ValueError:
            return None

    def sources(self) -> list[int]:
        """Source state of every edge."""
        if "src" not in self._cache:
            off = self.offsets
            self._cache["src"] = [s for s in range(len(self.states))
                                  for _ in range(off[s + 1] - off[s])]
        return self._cache["src"]

    def successors(self, s: int):
        a, b = self.offsets[s], self.offsets[s + 1]
        return list(zip(self.trans[a:b], self.dst[a:b]))

    def out_degree(self) -> list[int]:
        off = self.offsets
        return [off[s + 1] - off[s] for s in range(len(self.states))]

    def deadlocks(self) -> list[int]:
        return list(self.deads)

    @property
    def num_deadlocks(self) -> int:
        return len(self.deads)

    def trace_to(self, state: int) -> list[str]:
        names = self.net.transition_names
        return [names[self.pred_t[s]] for s in self.path_to(state)[1:]]

    def path_to(self, state: int) -> list[int]:
        out = [int(state)]
        while out[-1] > 0:
            out.append(self.pred[out[-1]])
        return out[::-1]

    def fired_transitions(self) -> set[int]:
        return {t for t, f in enumerate(self.fired) if f}

    def dead_transitions(self) -> list[str]:
        return [t.name for t, f in zip(self.net.transitions, self.fired) if not f]

    def place_bounds(self) -> dict[str, int]:
        every = 0
        for m in self.states:
            every |= m
        out = {}
        for name, o, w in zip(self.net.place_names, self.shifts, self.widths):
            k = (1 << w) - 1
            top = (every >> o) & k
            out[name] = max((m >> o) & k for m in self.states) if top > 1 else top
        return out

    def max_tokens_per_marking(self) -> int:
        return max(sum(m) for m in self.markings)


def plain_graph(net: Net, give_up: int | None = PLAIN_MAX_STATES) -> PlainGraph | None:
    """The reachability graph of ``net``, or ``None`` once it has more than ``give_up`` states
    (or a count wider than the compiled engine's fields): the caller then explores with
    :func:`petri.fast.reachability_graph`, which also decides unboundedness and state limits
    (a search that ends below ``give_up`` found a finite, hence bounded, state space)."""
    t0 = time.perf_counter()
    widths = [max(1, k.bit_length(), (p.capacity or 0).bit_length())
              for k, p in zip(net.initial_marking, net.places)]
    while True:
        try:
            return _explore(net, widths, give_up, t0)
        except _Overflow as exc:
            if widths[exc.place] >= _MAX_WIDTH:
                return None
            widths[exc.place] = min(_MAX_WIDTH, 2 * widths[exc.place])


def _explore(net, widths, give_up, t0):
    T = len(net.transitions)
    rule = net.rule
    shifts, o = [], 0
    for w in widths:
        shifts.append(o)
        o += w
    full = (1 << T) - 1
    delta = [sum(d << shifts[i] for i, d in rule.delta[t]) for t in range(T)]
    disabled = _enabled_function(net, widths, shifts)
    firings = _firings_function(T, delta)
    start = sum(k << shifts[p] for p, k in enumerate(net.initial_marking))
    states, pred, pred_t, index = [start], [-1], [-1], {start: 0}
    offsets, dst, trans, deads = [0], [], [], []
    fired = 0
    stop = float("inf") if give_up is None else give_up
    for i, m in enumerate(states):  # the list grows as it is read: breadth first
        acc = disabled(m)
        en = full & ~acc
        if (acc >> T) & en:
            _overflowing(net, (acc >> T) & en, m, widths, shifts)
        if not en:
            deads.append(i)
        fired |= en
        for t, d in firings(en):  # in transition order
            m2 = m + d
            j = index.get(m2)
            if j is None:
                j = len(states)
                if j >= stop:
                    return None
                index[m2] = j
                states.append(m2)
                pred.append(i)
                pred_t.append(t)
            dst.append(j)
            trans.append(t)
        offsets.append(len(dst))
    return PlainGraph(net, states, list(widths), shifts, pred, pred_t, offsets, dst, trans, deads,
                      [bool(fired >> t & 1) for t in range(T)], time.perf_counter() - t0)


def scc(g: PlainGraph) -> tuple[list[int], int]:
    """Strongly connected components (iterative Tarjan, the numbering of
    :func:`petri.behaviour.scc`): ``(component of each state, count)``."""
    n, off, dst = g.num_states, g.offsets, g.dst
    idx, low, onst, comp = [-1] * n, [0] * n, [False] * n, [-1] * n
    stack, counter, nc = [], 0, 0
    for r in range(n):
        if idx[r] >= 0:
            continue
        idx[r] = low[r] = counter
        counter += 1
        stack.append(r)
        onst[r] = True
        calls = [[r, off[r]]]
        while calls:
            top = calls[-1]
            v, k = top
            if k < off[v + 1]:
                top[1] = k + 1
                w = dst[k]
                if idx[w] < 0:
                    idx[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    onst[w] = True
                    calls.append([w, off[w]])
                elif onst[w] and idx[w] < low[v]:
                    low[v] = idx[w]
            else:
                calls.pop()
                if low[v] == idx[v]:
                    while True:
                        x = stack.pop()
                        onst[x] = False
                        comp[x] = nc
                        if x == v:
                            break
                    nc += 1
                if calls:
                    u = calls[-1][0]
                    if low[v] < low[u]:
                        low[u] = low[v]
    return comp, nc


def behaviour(g: PlainGraph) -> dict:
    """:func:`petri.behaviour.behaviour` of a :class:`PlainGraph` (the same keys and values)."""
    net = g.net
    dl = g.deadlocks()
    bounds = g.place_bounds()
    comp, nc = scc(g)
    src = g.sources()
    terminal = [True] * nc
    for s, d in zip(src, g.dst):
        if comp[s] != comp[d]:
            terminal[comp[s]] = False
    T = len(net.transitions)
    present = {c: set() for c in range(nc) if terminal[c]}
    for s, t in zip(src, g.trans):
        if terminal[comp[s]]:
            present[comp[s]].add(t)
    non_live = set()
    for ts in present.values():
        non_live |= set(range(T)) - ts
    ts = [c for c in range(nc) if terminal[c]]
    home = sum(1 for c in comp if c == ts[0]) if len(ts) == 1 else 0
    dead = g.dead_transitions()
    return {
        "states": g.num_states,
        "edges": g.num_edges,
        "deadlocks": len(dl),
        "first_deadlock": g.trace_to(dl[0]) if dl else None,
        "place_bounds": bounds,
        "bound": max(bounds.values()) if bounds else 0,
        "safe": all(v <= 1 for v in bounds.values()),
        "dead_transitions": dead,
        "quasi_live": not dead,
        "live": not non_live,
        "non_live_transitions": [net.transition_names[t] for t in sorted(non_live)],
        "reversible": nc == 1,
        "home_states": home,
        "initial_is_home": bool(home and comp[0] == ts[0]),
        "terminal_components": len(ts),
    }
