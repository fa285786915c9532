"""The compiled search that answers ``robobk check`` (:func:`petri.quick.summarise` runs it
above the plain search's threshold): states, edges, deadlocks with
shortest traces, place bounds, the largest marking and dead transitions.

The search is the count-only one (:func:`petri.count.count_states`: a hash set
holding the packed keys themselves, level by level) with every level kept,
so the states are stored once, in breadth-first order, and nothing else is
stored per state: no parent pointers, no edges, no index table.  The
deadlocks (their positions in their level) and the transitions that fired
are recorded in the pass; bounds and the largest marking are one compiled
pass over the levels.  A shortest trace to each deadlock is found afterwards
by walking the levels backwards: the parent of a state of level ``L`` is the
first state of level ``L - 1`` (in breadth-first order) with a successor
equal to it, by its first such transition — exactly the parent the
breadth-first search with parent pointers (:func:`petri.fast.reachability_graph`)
records, so both give the same traces.  That walk re-expands only the levels
above the deepest deadlock, and stops in each level once every wanted
parent is found.

Nets whose boundedness is not known in advance (no capacity, inhibitor or
P-invariant bounds every place) need parent pointers to detect a pumping
sequence; for them the summary comes from
:func:`~petri.fast.reachability_graph` without edges.

Examples
--------
>>> from petri.examples import philosophers
>>> s = summarise(philosophers(5))
>>> s.states, s.edges, len(s.deadlocks), len(s.deadlocks[0][1])
(243, 945, 2, 5)
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from . import _kernels as K
from .count import _count, implied_places, search_layout
from .fast import Progress, marking_summary, progress_wanted, reachability_graph, until_wide_enough
from .net import Net
from .packing import compile_rule, initial_widths
from .quick import Summary

__all__ = ["Summary", "summarise"]


def summarise(net: Net, max_states: int | None = None, progress: bool | None = None) -> Summary:
    """Explore ``net`` once and answer ``robobk check``'s questions.

    Raises :class:`~petri.errors.StateSpaceLimit` beyond ``max_states`` states
    and :class:`~petri.errors.Unbounded` for a net shown unbounded.
    """
    from .structural import structural_bounds

    if max_states is not None and max_states < 1:
        raise ValueError("max_states must be positive")
    t0 = time.perf_counter()
    bounds = structural_bounds(net)
    if not (net.has_capacities or net.has_inhibitors) and any(b is None for b in bounds):
        return _from_graph(net, reachability_graph(net, max_states, store_edges=False,
                                                   progress=progress, bounds=bounds), t0)
    widths = initial_widths(net, bounds)
    implied = implied_places(net)
    prog = Progress(progress_wanted(progress))
    res = until_wide_enough(
        net, widths,
        lambda: _count(net, search_layout(net, widths, implied), max_states, prog, keep=True), prog)
    lay = search_layout(net, widths, implied)
    _, n, ne, _, depth, peak, levels, deads, fired = res
    place_bounds, best = marking_summary(lay, levels)
    traces = _traces(compile_rule(net, lay), levels, deads)
    names = net.transition_names
    dls = [(lay.unpack(levels[L][q]), [names[t] for t in traces[(L, q)]])
           for L, d in enumerate(deads) for q in d.tolist()]
    return Summary(net, lay, n, ne, depth, dls, place_bounds, best, fired,
                   time.perf_counter() - t0, peak, "set")


def _from_graph(net, g, t0) -> Summary:
    pb = g.place_bounds()
    return Summary(net, g.layout, g.num_states, g.num_edges, -1,
                   [(g.marking(d), g.trace_to(d)) for d in g.deadlocks()],
                   [pb[p] for p in net.place_names], g.max_tokens_per_marking(), g.fired,
                   time.perf_counter() - t0, g.states.nbytes + g.pred.nbytes + g.pred_t.nbytes,
                   "graph")


def _traces(rule, levels, deads) -> dict:
    """A shortest trace (transition indices) to every deadlock, keyed ``(level, position)``."""
    need = [np.unique(d) for d in deads]
    link = {}  # level -> (wanted positions, their parents' positions, transitions)
    for L in range(len(levels) - 1, 0, -1):
        if need[L].size == 0:
            continue
        par = np.full(need[L].size, -1, np.int64)
        par_t = np.full(need[L].size, -1, np.int64)
        _parents(levels[L - 1], levels[L][need[L]], rule, par, par_t)
        link[L] = (need[L], par, par_t)
        need[L - 1] = np.union1d(need[L - 1], par)
    out = {}
    for L, d in enumerate(deads):
        for q in d.tolist():
            trace, lvl, pos = [], L, q
            while lvl > 0:
                want, par, par_t = link[lvl]
                j = int(np.searchsorted(want, pos))
                trace.append(int(par_t[j]))
                pos, lvl = int(par[j]), lvl - 1
            out[(L, q)] = trace[::-1]
    return out


@njit(cache=True)
def _parents(level, targets, rule, par, par_t):
    """For each marking ``targets[j]``: the first state ``par[j]`` of ``level`` (in
    order) with a successor equal to it, by the first such transition ``par_t[j]``."""
    m, W = targets.shape
    size = 16
    while size < 2 * m:
        size *= 2
    mask = np.uint64(size - 1)
    tab = np.full(size, -1, np.int64)
    for j in range(m):
        slot = K._hash(targets, j, W) & mask
        while tab[slot] >= 0:
            slot = (slot + K.ONE) & mask
        tab[slot] = j
    T = rule[0].shape[1]
    B = K.block(T)
    buf = np.zeros((B * T, W), dtype=np.uint64)
    buf_t = np.zeros(B * T, dtype=np.int64)
    ks = np.zeros(B, dtype=np.int64)
    cand = np.zeros(T, dtype=np.int64)
    left = m
    for lo in range(0, level.shape[0], B):
        hi = min(level.shape[0], lo + B)
        K.successors(level, lo, hi, buf, buf_t, 0, ks, cand, rule[0], rule[1], rule[2], rule[3],
                     rule[4], rule[5], rule[6], rule[7], rule[8], rule[9], rule[10], rule[11],
                     rule[12], rule[13])
        i = 0
        for q in range(lo, hi):
            for _ in range(ks[q - lo]):
                slot = K._hash(buf, i, W) & mask
                while tab[slot] >= 0:
                    j = tab[slot]
                    if K._same(targets, j, buf, i, W):
                        if par[j] < 0:
                            par[j] = q
                            par_t[j] = buf_t[i]
                            left -= 1
                        break
                    slot = (slot + K.ONE) & mask
                i += 1
        if left == 0:
            return
