"""Counting reachable states with the least memory (the benchmark's measure).

A level-by-level breadth-first search over a key-inline hash set: one memory
access per probe, no parent pointers (so no traces), and every place that a
P-invariant determines from the others left out of the key.

Examples
--------
>>> from petri.examples import philosophers
>>> c = count_states(philosophers(5))
>>> c.states, c.edges, c.deadlocks
(243, 945, 2)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .errors import StateSpaceLimit
from .fast import (Layout, ReachabilityGraph, _grow, _initial_widths, _net_arrays, _Progress,
                   _progress_wanted, reachability_graph)
from .net import Net

__all__ = ["Count", "count_states", "implied_places"]


@dataclass
class Count:
    """What :func:`count_states` measures."""

    states: int
    edges: int
    deadlocks: int
    depth: int
    seconds: float
    peak_bytes: int
    engine: str


def count_states(net: Net, max_states: int | None = None, progress: bool | None = None) -> Count:
    """Count reachable states, edges and deadlocks with the least memory.

    For nets whose places all fit 1-bit fields this is a level-by-level
    breadth-first search over a key-inline hash set (one memory access per
    probe, no parent pointers: no traces); otherwise it is
    :func:`reachability_graph` without edges.  ``peak_bytes`` is the largest
    total size of the search's arrays at any moment.

    Examples
    --------
    >>> from petri.examples import philosophers
    >>> count_states(philosophers(5)).states
    243
    """
    from . import _kernels as K
    from .structural import structural_bounds

    t0 = time.perf_counter()
    bounds = structural_bounds(net)
    lay = Layout.from_widths(_initial_widths(net, bounds), implied_places(net))
    kind, arrays = _net_arrays(net, lay) if lay.safe else ("general", None)
    monotone = not (net.has_capacities or net.has_inhibitors)
    if kind != "safe" or (monotone and any(b is None for b in bounds)):
        g = reachability_graph(net, max_states, store_edges=False, progress=progress, bounds=bounds)
        nbytes = g.states.nbytes + g.pred.nbytes + g.pred_t.nbytes
        dl = _count_deadlocks(net, g)
        return Count(g.num_states, g.num_edges, dl, -1, time.perf_counter() - t0, nbytes, "graph")
    pre, post, inh, cap1 = arrays[:4]
    T, W, KW = len(net.transitions), lay.nwords, lay.key_words
    prog = _Progress(_progress_wanted(progress))
    tsize = 1 << 12
    table = np.full((tsize, KW), K.EMPTY, np.uint64)
    m0 = lay.pack(net.initial_marking)
    io = np.zeros(8, np.int64)
    if m0[0] == K.EMPTY:
        io[6] = 1
    else:
        K.set_insert(table, m0, KW)
    io[3] = 1
    cur = m0.reshape(1, W).copy()
    ncur = 1
    nxt = np.zeros((max(1024, 4 * T), W), np.uint64)
    depth = 0
    peak = 0
    limit = max_states or 0
    try:
        while ncur:
            io[1] = 0
            io[2] = 0
            while True:
                K.count_level_safe(cur, ncur, nxt, table, pre, post, inh, cap1, io, 1 << 18, KW)
                peak = max(peak, table.nbytes + cur.nbytes + nxt.nbytes)
                st = int(io[0])
                prog.update(int(io[3]), 0, int(io[4]))
                if limit and io[3] > limit:
                    raise StateSpaceLimit(limit, int(io[3]))
                if st == 0:
                    break
                if st == 2:
                    nxt = _grow(nxt, max(nxt.shape[0] * 3 // 2, int(io[2]) + 4 * T))
                elif st == 3:
                    new = np.full((table.shape[0] * 2, KW), K.EMPTY, np.uint64)
                    K.set_rehash(table, new)
                    peak = max(peak, table.nbytes + new.nbytes + cur.nbytes + nxt.nbytes)
                    table = new
                elif st == 5:  # not 1-safe after all: the general engine decides
                    prog.close()
                    g = reachability_graph(net, max_states, store_edges=False, progress=progress,
                                           bounds=[None] * len(net.places))
                    return Count(g.num_states, g.num_edges, _count_deadlocks(net, g), -1,
                                 time.perf_counter() - t0,
                                 g.states.nbytes + g.pred.nbytes + g.pred_t.nbytes, "graph")
            nn = int(io[2])
            cur, nxt = nxt[:nn].copy(), np.zeros((max(1024, nn + 4 * T), W), np.uint64)
            ncur = nn
            if nn:
                depth += 1
    finally:
        prog.close()
    return Count(int(io[3]), int(io[4]), int(io[5]), depth, time.perf_counter() - t0, peak, "set")


def implied_places(net: Net, limit: int = 300) -> list[int]:
    """Places whose count a P-invariant determines from places kept in the key.

    A place is taken when it lies in the support of exactly one of the
    minimal P-invariants (so it is that invariant's only dropped place and
    every other place of the invariant is kept); one per invariant.
    """
    from .structural import net_semiflows

    ys = net_semiflows(net, limit)
    if not ys:
        return []
    count = np.zeros(len(net.places), dtype=np.int64)
    for y in ys:
        count += y != 0
    out = []
    for y in ys:
        for p in np.flatnonzero(y):
            if count[p] == 1:
                out.append(int(p))
                break
    return out


def _count_deadlocks(net: Net, g: ReachabilityGraph) -> int:
    return int(g.num_deadlocks)
