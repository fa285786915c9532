"""Partial-order reduction: a breadth-first search over stubborn sets.

In each state the search fires only the enabled transitions of a *stubborn
set* S (Valmari; the construction LoLA uses for P/T nets), closed under:

* an enabled transition in S brings every transition it can disable or that
  can disable it: those that take tokens from a place it reads, those it
  takes tokens from, those whose inhibitor places it fills or that fill its
  inhibitor places, and those that fill a place with a capacity it fills;
* a disabled transition in S brings, for one reason it is disabled (its
  *scapegoat*), every transition that can remove that reason: the producers
  of an input place short of tokens, the consumers of an inhibitor or
  capacity place too full.

Transitions outside S then commute with those inside and cannot disable
them, so every deadlock of the net is reached (deadlock mode).  For a safety
property ``AG φ`` (a state formula over places) two more conditions keep the
verdict: a set holding an enabled transition that changes a place of φ is
replaced by every enabled transition (visibility), and so is the set of a
state that closes a cycle (the ignoring
proviso, in its breadth-first form: a state with a reduced successor on its
own or an earlier level is expanded fully, and every cycle of the reduced
graph has such an edge, so it holds a fully expanded state).
Among the sets grown from each enabled transition the one with the fewest
enabled transitions is taken.

Breadth-first order keeps traces shortest *in the reduced graph*; they may be
longer than the full graph's shortest.  Place bounds and dead transitions
are not preserved by the reduction, so :func:`reduced_graph` does not give them.
The search does not detect unbounded nets: on those only ``max_states`` ends it.

Examples
--------
>>> from petri.examples import philosophers
>>> g = reduced_graph(philosophers(6))
>>> g.num_states < 3 ** 6, len(g.deadlocks())
(True, 2)
>>> check_invariant(philosophers(6), "Eat_1 + Eat_2 <= 1").holds
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _kernels as K
from .errors import StateSpaceLimit
from .fast import Progress, ReachabilityGraph, grow, progress_wanted, until_wide_enough
from .net import Net
from .packing import Layout, compile_rule, initial_widths

__all__ = ["reduced_graph", "check_invariant", "InvariantResult", "stubborn_tables"]


def _csr(lists, dtype=np.int64):
    off = np.zeros(len(lists) + 1, np.int64)
    off[1:] = np.cumsum([len(x) for x in lists])
    flat = np.array([v for x in lists for v in x], dtype=dtype)
    return off, flat


def stubborn_tables(net: Net) -> tuple:
    """The static relations the stubborn-set closure walks (CSR arrays):
    per transition its input, inhibitor and capacity-checked output arcs and
    the transitions in conflict with it; per place the transitions that
    increase and that decrease it."""
    pre, post, inh = net.pre, net.post, net.inhibit
    caps = net.capacities
    P, T = pre.shape
    inc = post > pre
    dec = pre > post
    ins = [[(p, int(pre[p, t])) for p in np.flatnonzero(pre[:, t])] for t in range(T)]
    inhs = [[(p, int(inh[p, t])) for p in np.flatnonzero(inh[:, t])] for t in range(T)]
    capc = [[(p, int(post[p, t] - pre[p, t]), int(caps[p])) for p in np.flatnonzero(post[:, t])
             if caps[p] >= 0] for t in range(T)]
    producers = [np.flatnonzero(inc[p]).tolist() for p in range(P)]
    consumers = [np.flatnonzero(dec[p]).tolist() for p in range(P)]
    readers = [np.flatnonzero(pre[p] > 0).tolist() for p in range(P)]
    inhibited = [np.flatnonzero(inh[p] > 0).tolist() for p in range(P)]
    conflicts = []
    for t in range(T):
        c = set()
        for p in np.flatnonzero(pre[:, t]):
            c.update(consumers[p])          # can disable t
        for p in np.flatnonzero(dec[:, t]):
            c.update(readers[p])            # t can disable them
        for p in np.flatnonzero(inc[:, t]):
            c.update(inhibited[p])          # t can disable them
            if caps[p] >= 0:
                c.update(producers[p])      # a shared capacity
        for p in np.flatnonzero(inh[:, t]):
            c.update(producers[p])          # can disable t
        c.discard(t)
        conflicts.append(sorted(c))
    out = []
    for lists, width in ((ins, 2), (inhs, 2), (capc, 3)):
        off = np.zeros(T + 1, np.int64)
        off[1:] = np.cumsum([len(x) for x in lists])
        flat = np.array([v for x in lists for v in x], dtype=np.int64).reshape(-1, width).T.copy()
        out += [off, flat]
    for rel in (producers, consumers, conflicts):
        out += list(_csr(rel))
    return tuple(out)


@njit(cache=True)
def _field(states, s, p, fw, fs, fm):
    return np.int64((states[s, fw[p]] >> fs[p]) & fm[p])


@njit(cache=True)
def _choose(states, s, k, succ_t, en_idx, por, visible, ag, fw, fs, fm, mark, stamp, work, sel):
    """Mark in ``sel`` the successors (of ``k``) the smallest stubborn set fires;
    returns how many, ``k`` when the state must be fully expanded, and the stamp."""
    in_off, in_a, inh_off, inh_a, cap_off, cap_a = por[0], por[1], por[2], por[3], por[4], por[5]
    pr_off, pr_t, co_off, co_t, cf_off, cf_t = por[6], por[7], por[8], por[9], por[10], por[11]
    best = k
    for i in range(k):
        sel[i] = True
    for seed in range(k):
        stamp += 1
        wl = 0
        t0 = succ_t[seed]
        mark[t0] = stamp
        work[wl] = t0
        wl += 1
        cnt = 0
        ok = True
        while wl > 0:
            wl -= 1
            t = work[wl]
            if en_idx[t] >= 0:
                if ag and visible[t]:
                    ok = False
                    break
                cnt += 1
                if cnt >= best:
                    ok = False
                    break
                for j in range(cf_off[t], cf_off[t + 1]):
                    u = cf_t[j]
                    if mark[u] != stamp:
                        mark[u] = stamp
                        work[wl] = u
                        wl += 1
                continue
            # disabled: one reason, and every transition that can remove it
            lo, hi, rel_off, rel_t, p = 0, 0, pr_off, pr_t, -1
            for a in range(in_off[t], in_off[t + 1]):
                if _field(states, s, in_a[0, a], fw, fs, fm) < in_a[1, a]:
                    p = in_a[0, a]
                    break
            if p < 0:
                rel_off, rel_t = co_off, co_t
                for a in range(inh_off[t], inh_off[t + 1]):
                    if _field(states, s, inh_a[0, a], fw, fs, fm) >= inh_a[1, a]:
                        p = inh_a[0, a]
                        break
            if p < 0:
                for a in range(cap_off[t], cap_off[t + 1]):
                    if _field(states, s, cap_a[0, a], fw, fs, fm) + cap_a[1, a] > cap_a[2, a]:
                        p = cap_a[0, a]
                        break
            if p >= 0:
                lo, hi = rel_off[p], rel_off[p + 1]
            for j in range(lo, hi):
                u = rel_t[j]
                if mark[u] != stamp:
                    mark[u] = stamp
                    work[wl] = u
                    wl += 1
        if ok:
            best = cnt
            for i in range(k):
                sel[i] = mark[succ_t[i]] == stamp
    return best, stamp


@njit(cache=True)
def bfs_stubborn(states, pred, pred_t, table, rule, por, visible, ag, deads, io, budget,
                 max_states):
    """Breadth-first search over stubborn sets (see the module docstring).

    ``io`` = ``[status, n_states, head, n_edges, aux, n_deadlocks, full_expansions,
    end_of_level]``.
    """
    masks, guard, owner, arc_off, ih, cc = rule[0], rule[1], rule[2], rule[3], rule[4], rule[5]
    trig_off, trig_t, free_t, fw, fs, fm, use_trig = (rule[6], rule[7], rule[8], rule[9], rule[10],
                                                      rule[11], rule[12])
    T = masks.shape[1]
    W = masks.shape[2]
    n, head, ne, nd, full, lvl_end = io[1], io[2], io[3], io[5], io[6], io[7]
    succ = np.zeros((T, W), dtype=np.uint64)
    succ_t = np.zeros(T, dtype=np.int64)
    cand = np.zeros(T, dtype=np.int64)
    ks = np.zeros(1, dtype=np.int64)
    en_idx = np.full(T, -1, dtype=np.int64)
    mark = np.zeros(T, dtype=np.int64)
    work = np.zeros(T + 1, dtype=np.int64)
    sel = np.zeros(T, dtype=np.bool_)
    stamp = 0
    done = 0
    status = K.DONE
    while head < n:
        if n + T > states.shape[0]:
            status = K.STATES_FULL
            break
        if (n + T) * 4 > table.shape[0] * 3:
            status = K.TABLE_FULL
            break
        if nd >= deads.shape[0]:
            status = K.DEADS_FULL
            break
        if done >= budget:
            status = K.BUDGET
            break
        s = head
        k = K.successors(states, s, s + 1, succ, succ_t, 0, ks, cand, masks, guard, owner, arc_off,
                         ih, cc, trig_off, trig_t, free_t, fw, fs, fm, use_trig, rule[13])
        if k < 0:
            io[4] = -1 - k
            status = K.OVERFLOW
            break
        for i in range(k):
            en_idx[succ_t[i]] = i
        if k > 1:
            nsel, stamp = _choose(states, s, k, succ_t, en_idx, por, visible, ag, fw, fs, fm,
                                  mark, stamp, work, sel)
        else:
            nsel = k
            sel[0] = True
        if nsel == k:
            full += 1
        if s == lvl_end:
            lvl_end = n  # the next breadth-first level starts here
        stop = K.DONE
        back = False
        for rnd in range(2):
            for i in range(k):
                if sel[i] != (rnd == 0):
                    continue
                r = K._lookup_insert(states, n, table, succ, i, W)
                if r < 0:
                    d = n
                    if max_states > 0 and d >= max_states:
                        K.table_remove_last(states, table, d)
                        stop = K.LIMIT
                        break
                    n += 1
                    pred[d] = s
                    pred_t[d] = succ_t[i]
                elif r < lvl_end:
                    back = True
                ne += 1
            # the ignoring proviso: a reduced state with a successor on its own or an earlier
            # level (every cycle has such an edge) is expanded fully
            if rnd == 1 or stop != K.DONE or not (ag and back and nsel < k):
                break
            full += 1
        for i in range(k):
            en_idx[succ_t[i]] = -1
        if stop != K.DONE:
            status = stop
            break
        if k == 0:
            deads[nd] = s
            nd += 1
        head += 1
        done += 1
    io[0] = status
    io[1] = n
    io[2] = head
    io[3] = ne
    io[5] = nd
    io[6] = full
    io[7] = lvl_end


def reduced_graph(net: Net, max_states: int | None = None, *, visible_places=None,
                  progress: bool | None = None) -> ReachabilityGraph:
    """Explore ``net`` breadth first over stubborn sets.

    Parameters
    ----------
    net : Net
    max_states : int, optional
        Stop with :class:`~petri.errors.StateSpaceLimit` once more states are found.
    visible_places : iterable of str, optional
        ``None``: deadlock mode (every deadlock is kept).  Otherwise the places
        of a safety property ``AG φ``: transitions that change one are visible,
        and the ignoring proviso applies, so that a state violating φ is
        reached if the net has one.

    Returns
    -------
    ReachabilityGraph
        Of the reduced state space, without edges; ``reduction`` holds the
        figures (states, edges, fully expanded states).
    """
    from .structural import structural_bounds

    if max_states is not None and max_states < 1:
        raise ValueError("max_states must be positive")
    ag = visible_places is not None
    visible = np.zeros(len(net.transitions), np.bool_)
    if ag:
        idx = [net.place_index[p] for p in visible_places]
        if idx:
            visible = (net.incidence[idx, :] != 0).any(axis=0)
    por = stubborn_tables(net)
    widths = initial_widths(net, structural_bounds(net))
    prog = Progress(progress_wanted(progress))
    t0 = time.perf_counter()
    def search():
        lay = Layout.for_net(net, widths)
        return _run(net, lay, compile_rule(net, lay), por, visible, ag, max_states, prog)

    res = until_wide_enough(net, widths, search, prog)
    lay = Layout.for_net(net, widths)
    _, states, pred, pred_t, ne, deads, full = res
    g = ReachabilityGraph(net, lay, states, pred, pred_t, None, None, None, ne,
                          time.perf_counter() - t0, deads=deads)
    g.reduction = {"method": "stubborn sets", "mode": "safety" if ag else "deadlock",
                   "states": g.num_states, "edges": ne, "fully_expanded": full}
    return g


def _run(net, lay, rule, por, visible, ag, max_states, prog):
    T, W = len(net.transitions), lay.nwords
    cap = 1024 + 2 * T
    states = np.zeros((cap, W), np.uint64)
    pred = np.full(cap, -1, np.int32)
    pred_t = np.full(cap, -1, np.int32 if T > 32767 else np.int16)
    tsize = 4096
    table = np.full(tsize, -1, np.int32)
    deads = np.zeros(1024, np.int32)
    K._lookup_insert(states, 0, table, lay.pack(net.initial_marking).reshape(1, W), 0, W)
    io = np.array([0, 1, 0, 0, 0, 0, 0, 0], np.int64)
    limit = 0 if max_states is None else int(max_states)
    S = K.Status
    while True:
        bfs_stubborn(states, pred, pred_t, table, rule, por, visible, ag, deads, io, 1 << 16, limit)
        status, n = int(io[0]), int(io[1])
        prog.update(n, int(io[2]), int(io[3]))
        if status == S.DONE:
            break
        if status == S.STATES_FULL:
            cap = max(cap * 3 // 2, n + 2 * T + 1024)
            states, pred, pred_t = grow(states, cap), grow(pred, cap), grow(pred_t, cap)
        elif status == S.TABLE_FULL:
            tsize *= 2
            table = np.full(tsize, -1, np.int32)
            K.rehash(states, n, table)
        elif status == S.DEADS_FULL:
            deads = grow(deads, deads.shape[0] * 4)
        elif status == S.OVERFLOW:
            return ("overflow", int(io[4]))
        elif status == S.LIMIT:
            raise StateSpaceLimit(limit, n)
    return ("ok", states[:n], pred[:n], pred_t[:n], int(io[3]), deads[: int(io[5])].copy(),
            int(io[6]))


@dataclass
class InvariantResult:
    """The verdict of :func:`check_invariant` on the reduced state space."""

    holds: bool
    trace: list
    marking: dict | None
    reduction: dict


def check_invariant(net: Net, formula: str, max_states: int | None = None) -> InvariantResult:
    """Check the safety property ``AG formula`` (a state formula over places:
    comparisons, ``!``, ``&``, ``|``, ``->``) on the stubborn-set reduced space.

    When it fails, ``trace`` reaches a marking that violates ``formula``
    (nearest in the reduced graph) and ``marking`` is that marking.
    """
    from ._ctl_array import _Ctx
    from .ctl import names_in, parse

    f = parse(formula, net)
    places, trans = names_in(f)
    if trans or not _is_state_formula(f):
        raise ValueError(f"check_invariant expects a state formula over places, found {formula!r}")
    g = reduced_graph(net, max_states, visible_places=sorted(places))
    ctx = _Ctx.__new__(_Ctx)  # only the state part of the evaluator: no edges needed
    ctx.g, ctx.n, ctx.memo = g, g.num_states, {}
    bad = np.flatnonzero(~ctx.sat(f))
    if bad.size == 0:
        return InvariantResult(True, [], None, g.reduction)
    s = int(bad[0])
    return InvariantResult(False, g.trace_to(s), net.marking_dict(g.marking(s)), g.reduction)


def _is_state_formula(f) -> bool:
    op = f[0]
    if op in ("true", "false", "cmp"):
        return True
    if op == "not":
        return _is_state_formula(f[1])
    if op in ("and", "or", "imp"):
        return _is_state_formula(f[1]) and _is_state_formula(f[2])
    return False
