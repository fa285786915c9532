"""A fast explicit-state engine: packed markings, a compiled hash set, BFS order.

Every place gets a bit field just wide enough for its bound (from its
capacity or a P-invariant; otherwise it starts narrow and is widened on
overflow, restarting the search).  For nets whose places are all 1-bit
fields the firing rule is a handful of word-wide mask operations.  The
visited set is an open-addressing hash table compiled with numba
(:mod:`petri._kernels`).  States are numbered in breadth-first order, so the
parent chain of every state is a shortest firing sequence and "the first
state with property φ" is a nearest one.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("toggle", [Place("a"), Place("b")],
...           [Transition("ab", inputs=["a"], outputs=["b"]),
...            Transition("ba", inputs=["b"], outputs=["a"])], initial={"a": 1})
>>> g = reachability_graph(net)
>>> g.num_states, g.num_edges, g.deadlocks()
(2, 2, [])
>>> g.marking(1), g.trace_to(1)
((0, 1), ['ab'])
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np

from .errors import StateSpaceLimit, Unbounded
from .net import Net

__all__ = ["Layout", "ReachabilityGraph", "reachability_graph", "count_states", "Count",
           "implied_places"]

U64 = np.uint64
UMAX = np.iinfo(np.uint64).max
MAX_WIDTH = 48
SMALL_GRAPH = 200_000


def _bits(k: int) -> int:
    return max(1, int(k).bit_length())


@dataclass(frozen=True)
class Layout:
    """Where each place's bit field lives: word index, shift, width."""

    widths: tuple[int, ...]
    word: np.ndarray
    shift: np.ndarray
    fmask: np.ndarray
    nwords: int

    key_words: int = 0

    @classmethod
    def from_widths(cls, widths, implied=()) -> "Layout":
        """Pack fields in place order; places in ``implied`` go last, from a fresh word.

        The first :attr:`key_words` words then hold every place that is not
        implied (determined by a P-invariant from the others), so they alone
        identify a marking.
        """
        implied = set(implied)
        order = [p for p in range(len(widths)) if p not in implied] + sorted(implied)
        word, shift = [0] * len(widths), [0] * len(widths)
        w, used = 0, 0
        key_words = None
        for k, p in enumerate(order):
            b = widths[p]
            if p in implied and key_words is None:
                key_words = w + 1 if used else w
                if used:
                    w, used = w + 1, 0
            if used + b > 64:
                w, used = w + 1, 0
            word[p], shift[p] = w, used
            used += b
        nwords = w + 1
        return cls(tuple(int(b) for b in widths), np.array(word, dtype=np.int64),
                   np.array(shift, dtype=np.uint64),
                   np.array([(1 << b) - 1 for b in widths], dtype=np.uint64), nwords,
                   nwords if not key_words else key_words)

    @property
    def safe(self) -> bool:
        return all(b == 1 for b in self.widths)

    def pack(self, m) -> np.ndarray:
        out = np.zeros(self.nwords, dtype=np.uint64)
        for p, k in enumerate(m):
            if k > int(self.fmask[p]):
                raise OverflowError(p)
            out[self.word[p]] |= U64(int(k)) << self.shift[p]
        return out

    def unpack(self, words) -> tuple:
        return tuple(int((int(words[self.word[p]]) >> int(self.shift[p])) & int(self.fmask[p]))
                     for p in range(len(self.widths)))

    def column(self, states: np.ndarray, p: int) -> np.ndarray:
        """Token count of place ``p`` in every state (int64 vector)."""
        return ((states[:, self.word[p]] >> self.shift[p]) & self.fmask[p]).astype(np.int64)


def _initial_widths(net: Net, bounds) -> list[int]:
    m0 = net.initial_marking
    out = []
    for p in range(len(net.places)):
        b = bounds[p]
        if b is not None:
            out.append(_bits(max(b, m0[p], 1)))
        else:
            w = max(m0[p], int(net.post[p].max(initial=0)), 1)
            out.append(_bits(w))
    return out


class ReachabilityGraph:
    """The reachability graph of a bounded net, as compact arrays.

    Attributes
    ----------
    net : Net
    layout : Layout
    states : ndarray (n, W) uint64
        Packed markings, in breadth-first order (state 0 is the initial one).
    pred, pred_t : ndarray (n,) int32
        BFS parent state and transition (``-1`` for the initial state).
    offsets, dst, trans : ndarray or None
        The edges in CSR form (successors of ``s``: ``dst[offsets[s]:offsets[s+1]]``),
        or ``None`` when exploration ran with ``store_edges=False``.
    num_edges : int
    seconds : float
        Exploration time.
    """

    def __init__(self, net, layout, states, pred, pred_t, offsets, dst, trans, num_edges, seconds):
        self.net = net
        self.layout = layout
        self.states = states
        self.pred = pred
        self.pred_t = pred_t
        self.offsets = offsets
        self.dst = dst
        self.trans = trans
        self.num_edges = int(num_edges)
        self.seconds = seconds
        self._cache = {}

    # ------------------------------------------------------------------ basics
    @property
    def num_states(self) -> int:
        return int(self.states.shape[0])

    def __len__(self):
        return self.num_states

    def marking(self, i: int) -> tuple:
        """The marking of state ``i`` as a tuple in place order."""
        return self.layout.unpack(self.states[i])

    def marking_array(self) -> np.ndarray:
        """All markings as an ``(n, |P|)`` int64 array (memory: 8·n·|P| bytes)."""
        if "ma" not in self._cache:
            cols = [self.layout.column(self.states, p) for p in range(len(self.net.places))]
            self._cache["ma"] = np.stack(cols, axis=1) if cols else np.zeros((self.num_states, 0), np.int64)
        return self._cache["ma"]

    def tokens(self, place: str) -> np.ndarray:
        """Token count of ``place`` in every state."""
        return self.layout.column(self.states, self.net.place_index[place])

    def index_of(self, marking) -> int | None:
        """State index of a marking (tuple or mapping), or ``None`` if unreachable."""
        m = self.net.marking(marking)
        try:
            key = self.layout.pack(m)
        except OverflowError:
            return None
        hits = np.flatnonzero((self.states == key).all(axis=1))
        return int(hits[0]) if hits.size else None

    def _need_edges(self):
        if self.offsets is None:
            raise ValueError("this graph was explored without edges (store_edges=False)")

    def sources(self) -> np.ndarray:
        """Source state of every edge (the CSR row index, expanded)."""
        self._need_edges()
        if "src" not in self._cache:
            self._cache["src"] = np.repeat(np.arange(self.num_states, dtype=np.int64),
                                           np.diff(self.offsets))
        return self._cache["src"]

    def successors(self, s: int):
        """``(transition index, target state)`` pairs of state ``s``."""
        self._need_edges()
        a, b = self.offsets[s], self.offsets[s + 1]
        return list(zip(self.trans[a:b].tolist(), self.dst[a:b].tolist()))

    def out_degree(self) -> np.ndarray:
        self._need_edges()
        return np.diff(self.offsets)

    # ------------------------------------------------------------------ answers
    def deadlocks(self) -> list[int]:
        """States with no enabled transition, in BFS order (nearest first)."""
        return [int(i) for i in np.flatnonzero(self.out_degree() == 0)]

    def trace_to(self, state: int) -> list[str]:
        """A shortest firing sequence from the initial marking to ``state``."""
        names = self.net.transition_names
        out = []
        state = int(state)
        while state > 0:
            out.append(names[int(self.pred_t[state])])
            state = int(self.pred[state])
        return out[::-1]

    def path_to(self, state: int) -> list[int]:
        """The states along :meth:`trace_to`, from 0 to ``state``."""
        out = [int(state)]
        while out[-1] > 0:
            out.append(int(self.pred[out[-1]]))
        return out[::-1]

    def fired_transitions(self) -> set[int]:
        self._need_edges()
        return set(np.unique(self.trans).tolist())

    def dead_transitions(self) -> list[str]:
        """Transitions that fire in no reachable marking (L0-live)."""
        fired = self.fired_transitions()
        return [t.name for i, t in enumerate(self.net.transitions) if i not in fired]

    def place_bounds(self) -> dict[str, int]:
        """Maximum tokens of each place over the reachable markings."""
        return {n: int(self.layout.column(self.states, p).max(initial=0))
                for p, n in enumerate(self.net.place_names)}

    def max_tokens_per_marking(self) -> int:
        tot = np.zeros(self.num_states, dtype=np.int64)
        for p in range(len(self.net.places)):
            tot += self.layout.column(self.states, p)
        return int(tot.max(initial=0))

    # ------------------------------------------------------------------ compatibility views
    @property
    def markings(self) -> list[tuple]:
        """All markings as tuples (built on first use; meant for small graphs)."""
        if "markings" not in self._cache:
            self._cache["markings"] = [tuple(r) for r in self.marking_array().tolist()]
        return self._cache["markings"]

    @property
    def index(self) -> dict:
        if "index" not in self._cache:
            self._cache["index"] = {m: i for i, m in enumerate(self.markings)}
        return self._cache["index"]

    @property
    def edges(self) -> list[tuple[int, int, int]]:
        """``(source, transition index, target)`` triples (built on first use)."""
        if "edges" not in self._cache:
            self._cache["edges"] = list(zip(self.sources().tolist(), self.trans.tolist(),
                                            self.dst.tolist()))
        return self._cache["edges"]

    @property
    def parent(self) -> list[tuple[int, int]]:
        return list(zip(self.pred.tolist(), self.pred_t.tolist()))

    def graph(self):
        """The graph as a :class:`networkx.MultiDiGraph` (nodes carry ``marking``,
        edges ``transition``); refuses graphs over 200,000 states — use the arrays."""
        import networkx as nx

        if self.num_states > SMALL_GRAPH:
            raise ValueError(f"{self.num_states} states is too many for networkx; use the CSR arrays")
        g = nx.MultiDiGraph()
        for i, m in enumerate(self.markings):
            g.add_node(i, marking=m)
        names = self.net.transition_names
        for s, t, d in self.edges:
            g.add_edge(s, d, transition=names[t])
        return g


class _Progress:
    def __init__(self, enabled):
        self.enabled = bool(enabled)
        self.t0 = time.perf_counter()
        self.last = self.t0
        self.shown = False

    def update(self, n, head, ne, final=False):
        if not self.enabled:
            return
        now = time.perf_counter()
        self.final = (n, head, ne)
        if now - self.last < 0.5 and not final:
            return
        self.last = now
        rate = n / max(now - self.t0, 1e-9)
        sys.stderr.write(f"\r  states {n:>12,}  edges {ne:>13,}  queue {n - head:>11,}  "
                         f"{rate:>11,.0f} states/s")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.enabled and getattr(self, "final", None):
            self.update(*self.final, final=True)
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _progress_wanted(progress):
    if progress is None:
        try:
            return sys.stderr.isatty()
        except (AttributeError, ValueError):
            return False
    return bool(progress)


def reachability_graph(net: Net, max_states: int | None = None, *, store_edges: bool = True,
                       progress: bool | None = None, bounds=None) -> ReachabilityGraph:
    """Explore the reachable markings of ``net`` breadth first.

    Parameters
    ----------
    net : Net
    max_states : int, optional
        Stop with :class:`~petri.errors.StateSpaceLimit` once more states are found.
    store_edges : bool
        Keep the edges (CSR arrays); without them only states, parents and the
        edge count are kept (what a state count needs; ~4 bytes less per edge).
    progress : bool, optional
        Print a progress line on stderr every half second; default: only when
        stderr is a terminal.
    bounds : list of int or None, optional
        Known per-place bounds (default: from capacities and P-invariants).

    Returns
    -------
    ReachabilityGraph

    Raises
    ------
    StateSpaceLimit
    Unbounded
        When a reachable marking strictly covers an ancestor on its BFS path
        (only decided this way for nets without capacities and inhibitor
        arcs, where covering proves unboundedness; for those other nets only
        the state limit ends an infinite search).

    Notes
    -----
    Cost: O(|S|·|T|·W) word operations plus one hash probe per edge; memory
    about ``8·W + 4/load`` bytes per state in the table plus 8 bytes of
    parent data, plus 8 bytes per edge when edges are stored.
    """
    from . import _kernels as K
    from .structural import structural_bounds

    if max_states is not None and max_states < 1:
        raise ValueError("max_states must be positive")
    if bounds is None:
        bounds = structural_bounds(net)
    monotone = not (net.has_capacities or net.has_inhibitors)
    check_pump = monotone and any(b is None for b in bounds)
    widths = _initial_widths(net, bounds)
    prog = _Progress(_progress_wanted(progress))
    t0 = time.perf_counter()
    try:
        while True:
            res = _run(net, Layout.from_widths(widths), K, max_states, store_edges, check_pump, prog)
            if res[0] == "overflow":
                p = res[1]
                if widths[p] >= MAX_WIDTH:
                    raise Unbounded([net.place_names[p]], [])
                widths[p] = min(MAX_WIDTH, widths[p] * 2)
                continue
            break
    finally:
        prog.close()
    _, layout, states, pred, pred_t, offsets, dst, trans, ne, ndead = res
    g = ReachabilityGraph(net, layout, states, pred, pred_t, offsets, dst, trans, ne,
                          time.perf_counter() - t0)
    g.num_deadlocks = ndead
    return g


def _net_arrays(net: Net, lay: Layout):
    """Kernel inputs for the layout: masks (safe) or arc tables (general)."""
    T, W = len(net.transitions), lay.nwords
    pre, post, inh = net.pre, net.post, net.inhibit
    caps = net.capacities
    safe = lay.safe and int(pre.max(initial=0)) <= 1 and int(post.max(initial=0)) <= 1 \
        and int(inh.max(initial=0)) <= 1
    if safe:
        mp = np.zeros((T, W), np.uint64)
        mq = np.zeros((T, W), np.uint64)
        mi = np.zeros((T, W), np.uint64)
        mc = np.zeros((T, W), np.uint64)
        for t in range(T):
            for p in range(len(net.places)):
                bit = U64(1) << lay.shift[p]
                w = lay.word[p]
                if pre[p, t]:
                    mp[t, w] |= bit
                if post[p, t]:
                    mq[t, w] |= bit
                    if caps[p] == 1:
                        mc[t, w] |= bit
                if inh[p, t]:
                    mi[t, w] |= bit
        return "safe", (mp, mq, mi, mc, *_triggers(net))
    sub = np.zeros((T, W), np.uint64)
    add = np.zeros((T, W), np.uint64)
    ia = [[], [], [], []]
    ha = [[], [], [], []]
    ca = [[], [], [], [], [], []]
    ioff, hoff, coff = [0], [0], [0]
    for t in range(T):
        for p in range(len(net.places)):
            w, s, fm = int(lay.word[p]), lay.shift[p], lay.fmask[p]
            if pre[p, t]:
                sub[t, w] += U64(int(pre[p, t])) << s
                for lst, v in zip(ia, (w, s, fm, U64(int(pre[p, t])))):
                    lst.append(v)
            if post[p, t]:
                add[t, w] += U64(int(post[p, t])) << s
            if inh[p, t]:
                for lst, v in zip(ha, (w, s, fm, U64(int(inh[p, t])))):
                    lst.append(v)
            inc = int(post[p, t]) - int(pre[p, t])
            if inc > 0:
                cap = UMAX if caps[p] < 0 else U64(int(caps[p]))
                for lst, v in zip(ca, (w, s, fm, U64(inc), cap, p)):
                    lst.append(v)
        ioff.append(len(ia[0]))
        hoff.append(len(ha[0]))
        coff.append(len(ca[0]))

    def arr(lst, dt):
        return np.array(lst, dtype=dt)

    kinds = (np.int64, np.uint64, np.uint64, np.uint64)
    return "general", (
        sub, add, arr(ioff, np.int64), *[arr(x, k) for x, k in zip(ia, kinds)],
        arr(hoff, np.int64), *[arr(x, k) for x, k in zip(ha, kinds)],
        arr(coff, np.int64), *[arr(x, k) for x, k in
                               zip(ca, (np.int64, np.uint64, np.uint64, np.uint64, np.uint64, np.int64))],
        *_triggers(net),
    )


def _triggers(net: Net):
    """Group transitions by a trigger place: the input place the fewest
    transitions consume (a transition can only fire when it is marked).

    Returns ``(trig_off, trig_t, free_t)``: the transitions of place ``p`` are
    ``trig_t[trig_off[p]:trig_off[p+1]]``; ``free_t`` have no input place.
    """
    pre = net.pre > 0
    users = pre.sum(axis=1)
    groups = [[] for _ in range(len(net.places))]
    free = []
    for t in range(len(net.transitions)):
        ins = np.flatnonzero(pre[:, t])
        if ins.size == 0:
            free.append(t)
            continue
        p = int(ins[np.argmin(users[ins])])
        groups[p].append(t)
    off = np.zeros(len(groups) + 1, dtype=np.int64)
    off[1:] = np.cumsum([len(g) for g in groups])
    flat = np.array([t for g in groups for t in g], dtype=np.int64)
    return off, flat, np.array(free, dtype=np.int64)


def _grow(a, n):
    out = np.empty((n,) + a.shape[1:], dtype=a.dtype)
    out[: a.shape[0]] = a
    return out


def _run(net, lay, K, max_states, store_edges, check_pump, prog):
    kind, arrays = _net_arrays(net, lay)
    T, W = len(net.transitions), lay.nwords
    cap = 1024 + 2 * T
    states = np.zeros((cap, W), np.uint64)
    pred = np.full(cap, -1, np.int32)
    pred_t = np.full(cap, -1, np.int32)
    minsum = np.zeros(cap if check_pump else 1, np.int64)
    tsize = 4096
    while tsize * 3 < 4 * cap:
        tsize *= 2
    table = np.full(tsize, -1, np.int32)
    ecap = 4 * cap if store_edges else 1
    offsets = np.zeros(cap + 1 if store_edges else 1, np.int64)
    edst = np.zeros(ecap, np.int32)
    etr = np.zeros(ecap, np.int32 if T > 32767 else np.int16)
    try:
        m0 = lay.pack(net.initial_marking)
    except OverflowError as exc:  # pragma: no cover - widths cover the initial marking
        return ("overflow", exc.args[0])
    K._lookup_insert(states, 0, table, m0, W)
    if check_pump:
        minsum[0] = sum(net.initial_marking)
    io = np.array([0, 1, 0, 0, 0, 0], np.int64)
    limit = 0 if max_states is None else int(max_states)
    budget = 1 << 18
    while True:
        if kind == "safe":
            K.bfs_safe(states, pred, pred_t, table, *arrays, offsets, edst, etr, minsum,
                       lay.word, lay.shift, lay.fmask, io, store_edges, check_pump, budget, limit)
        else:
            K.bfs_general(states, pred, pred_t, table, *arrays, offsets, edst, etr, minsum,
                          lay.word, lay.shift, lay.fmask, io, store_edges, check_pump, budget, limit)
        status, n, head, ne = int(io[0]), int(io[1]), int(io[2]), int(io[3])
        prog.update(n, head, ne)
        if status == 0:
            break
        if status == 1:
            continue
        if status == 2:
            new = max(cap * 3 // 2, n + 2 * T + 1024)
            states, pred, pred_t = _grow(states, new), _grow(pred, new), _grow(pred_t, new)
            if check_pump:
                minsum = _grow(minsum, new)
            if store_edges:
                offsets = _grow(offsets, new + 1)
            cap = new
        elif status == 3:
            tsize *= 2
            table = np.full(tsize, -1, np.int32)
            K.rehash(states, n, table)
        elif status == 4:
            new = max(edst.shape[0] * 3 // 2, ne + 2 * T + 1024)
            edst, etr = _grow(edst, new), _grow(etr, new)
        elif status == 5:
            return ("overflow", int(io[4]))
        elif status == 6:
            raise StateSpaceLimit(limit, n)
        elif status == 7:
            d = int(io[4])
            g = ReachabilityGraph(net, lay, states[: n], pred[: n], pred_t[: n], None, None, None,
                                  ne, 0.0)
            m, trace = g.marking(d), g.trace_to(d)
            a = int(pred[d])
            grow = []
            while a >= 0:
                am = g.marking(a)
                if all(x >= y for x, y in zip(m, am)) and m != am:
                    grow = [nm for nm, x, y in zip(net.place_names, m, am) if x > y]
                    break
                a = int(pred[a])
            raise Unbounded(grow, trace)
    states = states[:n].copy()
    pred = pred[:n].copy()
    pred_t = pred_t[:n].copy()
    if store_edges:
        offsets = offsets[: n + 1].copy()
        edst = edst[:ne].copy()
        etr = etr[:ne].copy()
    else:
        offsets = edst = etr = None
    return ("ok", lay, states, pred, pred_t, offsets, edst, etr, ne, int(io[5]))


def __getattr__(name):
    # the count-only search lives in petri.count; re-exported here
    if name in ("Count", "count_states", "implied_places"):
        from . import count

        return getattr(count, name)
    raise AttributeError(f"module 'petri.fast' has no attribute {name!r}")
