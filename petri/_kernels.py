"""Compiled inner loops of the explicit-state engine (numba).

Markings are packed into ``W`` 64-bit words: each place owns a bit field of
its own width that never crosses a word boundary.  The visited set is an
open-addressing hash table (linear probing) of ``int32`` state indices whose
keys live in the ``states`` array itself, so a stored state costs its packed
words plus about 5–11 bytes of table.

Each kernel expands states ``head, head+1, …`` in breadth-first order until
the queue is empty or it has to hand control back to Python (a buffer is
full, the budget of expansions is used up, a field overflowed, the state
limit was hit, or a marking covers an ancestor).  Python grows the buffers
and calls again; no state is ever half-expanded.

Status codes returned in ``io[0]``:

====  ==================================================================
0     done: every state expanded
1     budget used up (Python prints progress and calls again)
2     ``states`` / ``pred`` arrays full
3     hash table too full
4     edge arrays full
5     a place overflowed its bit field (place index in ``io[4]``)
6     the state limit was reached
7     a marking strictly covers an ancestor (new state index in ``io[4]``)
====  ==================================================================
"""

from __future__ import annotations

import numpy as np
from numba import njit

MIX1 = np.uint64(0xBF58476D1CE4E5B9)
MIX2 = np.uint64(0x94D049BB133111EB)
GOLD = np.uint64(0x9E3779B97F4A7C15)
EMPTY = np.uint64(0xFFFFFFFFFFFFFFFF)


@njit(cache=True, inline="always")
def _mix(x):
    x = x ^ (x >> np.uint64(30))
    x = x * MIX1
    x = x ^ (x >> np.uint64(27))
    x = x * MIX2
    x = x ^ (x >> np.uint64(31))
    return x


@njit(cache=True, inline="always")
def _hash(key, W):
    h = GOLD
    for w in range(W):
        h = _mix(h ^ key[w])
    return h


@njit(cache=True)
def _lookup_insert(states, n, table, key, W):
    """Index of ``key`` in the set, or ``-1 - n`` after inserting it as state ``n``."""
    mask = np.uint64(table.shape[0] - 1)
    slot = _hash(key, W) & mask
    while True:
        idx = table[slot]
        if idx < 0:
            table[slot] = n
            for w in range(W):
                states[n, w] = key[w]
            return -1 - n
        same = True
        for w in range(W):
            if states[idx, w] != key[w]:
                same = False
                break
        if same:
            return idx
        slot = (slot + np.uint64(1)) & mask


@njit(cache=True)
def rehash(states, n, table):
    """Fill an empty (all ``-1``) ``table`` with states ``0 … n-1``."""
    W = states.shape[1]
    mask = np.uint64(table.shape[0] - 1)
    for i in range(n):
        slot = _hash(states[i], W) & mask
        while table[slot] >= 0:
            slot = (slot + np.uint64(1)) & mask
        table[slot] = i


@njit(cache=True, inline="always")
def _candidates(states, s, fw, fs, fm, trig_off, trig_t, free_t, cand):
    """Transitions worth testing in state ``s``, in index order: those whose
    trigger place (an input place) is marked, and those without inputs."""
    nc = 0
    for p in range(fw.shape[0]):
        if ((states[s, fw[p]] >> fs[p]) & fm[p]) != 0:
            for k in range(trig_off[p], trig_off[p + 1]):
                cand[nc] = trig_t[k]
                nc += 1
    for k in range(free_t.shape[0]):
        cand[nc] = free_t[k]
        nc += 1
    for i in range(1, nc):  # insertion sort: a handful of entries
        x = cand[i]
        j = i - 1
        while j >= 0 and cand[j] > x:
            cand[j + 1] = cand[j]
            j -= 1
        cand[j + 1] = x
    return nc


@njit(cache=True)
def _covers_ancestor(states, pred, d, fw, fs, fm):
    """Whether state ``d`` strictly covers a state on its BFS parent chain."""
    P = fw.shape[0]
    a = pred[d]
    while a >= 0:
        ge = True
        gt = False
        for p in range(P):
            x = (states[d, fw[p]] >> fs[p]) & fm[p]
            y = (states[a, fw[p]] >> fs[p]) & fm[p]
            if x < y:
                ge = False
                break
            if x > y:
                gt = True
        if ge and gt:
            return True
        a = pred[a]
    return False


@njit(cache=True)
def _popcount(states, i, fw, fs, fm):
    tot = 0
    for p in range(fw.shape[0]):
        tot += np.int64((states[i, fw[p]] >> fs[p]) & fm[p])
    return tot


@njit(cache=True)
def bfs_safe(states, pred, pred_t, table, pre, post, inh, cap1, trig_off, trig_t, free_t,
             offsets, edst, etr, minsum, fw, fs, fm, io, store_edges, check_pump, budget,
             max_states):
    """Breadth-first expansion for nets whose places are all 1-bit fields.

    ``pre/post/inh/cap1`` are ``T × W`` bit masks; ``inc_t`` lists the
    ``trig_off/trig_t/free_t`` group the transitions by trigger place (see
    :func:`_candidates`).  ``io`` = ``[status, n_states, head, n_edges, aux, deadlocks]``.
    """
    n = io[1]
    head = io[2]
    ne = io[3]
    T = pre.shape[0]
    W = pre.shape[1]
    cap_states = states.shape[0]
    tsize = table.shape[0]
    cap_edges = edst.shape[0]
    key = np.zeros(W, dtype=np.uint64)
    cand = np.zeros(T, dtype=np.int64)
    done = 0
    while head < n:
        if n + T > cap_states:
            io[0] = 2
            break
        if (n + T) * 4 > tsize * 3:
            io[0] = 3
            break
        if store_edges and ne + T > cap_edges:
            io[0] = 4
            break
        if done >= budget:
            io[0] = 1
            break
        s = head
        status = 0
        nc = _candidates(states, s, fw, fs, fm, trig_off, trig_t, free_t, cand)
        fired = 0
        for ci in range(nc):
            t = cand[ci]
            ok = True
            ovf = False
            for w in range(W):
                m = states[s, w]
                if (m & pre[t, w]) != pre[t, w]:
                    ok = False
                    break
                if (m & inh[t, w]) != 0:
                    ok = False
                    break
            if not ok:
                continue
            for w in range(W):
                m = states[s, w]
                clash = (m & ~pre[t, w]) & post[t, w]
                if clash != 0:
                    if (clash & cap1[t, w]) != 0:
                        ok = False
                        break
                    if not ovf:
                        ovf = True
                        # which place: lowest clashing bit of this word
                        b = 0
                        while ((clash >> np.uint64(b)) & np.uint64(1)) == 0:
                            b += 1
                        for p in range(fw.shape[0]):
                            if fw[p] == w and fs[p] == b:
                                io[4] = p
            if not ok:
                continue
            if ovf:
                status = 5
                break
            for w in range(W):
                key[w] = (states[s, w] & ~pre[t, w]) | post[t, w]
            fired += 1
            r = _lookup_insert(states, n, table, key, W)
            if r < 0:
                d = n
                if max_states > 0 and d >= max_states:
                    table_remove_last(states, table, d)
                    status = 6
                    break
                n += 1
                pred[d] = s
                pred_t[d] = t
                if check_pump:
                    tot = _popcount(states, d, fw, fs, fm)
                    minsum[d] = min(minsum[s], tot)
                    if tot > minsum[s] and _covers_ancestor(states, pred, d, fw, fs, fm):
                        io[4] = d
                        status = 7
            else:
                d = r
            if store_edges:
                edst[ne] = d
                etr[ne] = t
            ne += 1
            if status == 7:
                break
        if status != 0:
            io[0] = status
            io[1] = n
            io[3] = ne
            io[2] = head
            return
        if fired == 0:
            io[5] += 1
        head += 1
        if store_edges:
            offsets[head] = ne
        done += 1
    else:
        io[0] = 0
    io[1] = n
    io[2] = head
    io[3] = ne


@njit(cache=True)
def table_remove_last(states, table, d):
    """Undo the insertion of state ``d`` (the most recent one) from ``table``."""
    W = states.shape[1]
    mask = np.uint64(table.shape[0] - 1)
    slot = _hash(states[d], W) & mask
    while table[slot] != d:
        slot = (slot + np.uint64(1)) & mask
    table[slot] = -1
    # re-insert the rest of the probe run so that lookups stay correct
    slot = (slot + np.uint64(1)) & mask
    while table[slot] >= 0:
        i = table[slot]
        table[slot] = -1
        s2 = _hash(states[i], W) & mask
        while table[s2] >= 0:
            s2 = (s2 + np.uint64(1)) & mask
        table[s2] = i
        slot = (slot + np.uint64(1)) & mask


@njit(cache=True)
def bfs_general(states, pred, pred_t, table, sub, add, in_off, in_w, in_s, in_m, in_k,
                inh_off, inh_w, inh_s, inh_m, inh_k, ch_off, ch_w, ch_s, ch_m, ch_inc, ch_cap, ch_p,
                trig_off, trig_t, free_t,
                offsets, edst, etr, minsum, fw, fs, fm, io, store_edges, check_pump, budget,
                max_states):
    """Breadth-first expansion for any layout of bit fields (weights, counters).

    For transition ``t``: input arcs ``in_off[t]:in_off[t+1]`` (word, shift,
    field mask, weight); inhibitor arcs likewise (enabled while the field is
    below the weight); output checks for places whose count grows by
    ``ch_inc`` (capacity ``ch_cap``, the largest ``uint64`` when unlimited,
    place index ``ch_p``).
    ``sub``/``add`` are the packed pre- and post-vectors.
    """
    n = io[1]
    head = io[2]
    ne = io[3]
    T = sub.shape[0]
    W = sub.shape[1]
    cap_states = states.shape[0]
    tsize = table.shape[0]
    cap_edges = edst.shape[0]
    key = np.zeros(W, dtype=np.uint64)
    cand = np.zeros(T, dtype=np.int64)
    done = 0
    while head < n:
        if n + T > cap_states:
            io[0] = 2
            break
        if (n + T) * 4 > tsize * 3:
            io[0] = 3
            break
        if store_edges and ne + T > cap_edges:
            io[0] = 4
            break
        if done >= budget:
            io[0] = 1
            break
        s = head
        status = 0
        nc = _candidates(states, s, fw, fs, fm, trig_off, trig_t, free_t, cand)
        fired = 0
        for ci in range(nc):
            t = cand[ci]
            ok = True
            for a in range(in_off[t], in_off[t + 1]):
                if ((states[s, in_w[a]] >> in_s[a]) & in_m[a]) < in_k[a]:
                    ok = False
                    break
            if not ok:
                continue
            for a in range(inh_off[t], inh_off[t + 1]):
                if ((states[s, inh_w[a]] >> inh_s[a]) & inh_m[a]) >= inh_k[a]:
                    ok = False
                    break
            if not ok:
                continue
            ovf = -1
            for a in range(ch_off[t], ch_off[t + 1]):
                after = ((states[s, ch_w[a]] >> ch_s[a]) & ch_m[a]) + ch_inc[a]
                if after > ch_cap[a]:
                    ok = False
                    break
                if after > ch_m[a]:
                    ovf = ch_p[a]
            if not ok:
                continue
            if ovf >= 0:
                io[4] = ovf
                status = 5
                break
            for w in range(W):
                key[w] = states[s, w] - sub[t, w] + add[t, w]
            fired += 1
            r = _lookup_insert(states, n, table, key, W)
            if r < 0:
                d = n
                if max_states > 0 and d >= max_states:
                    table_remove_last(states, table, d)
                    status = 6
                    break
                n += 1
                pred[d] = s
                pred_t[d] = t
                if check_pump:
                    tot = _popcount(states, d, fw, fs, fm)
                    minsum[d] = min(minsum[s], tot)
                    if tot > minsum[s] and _covers_ancestor(states, pred, d, fw, fs, fm):
                        io[4] = d
                        status = 7
            else:
                d = r
            if store_edges:
                edst[ne] = d
                etr[ne] = t
            ne += 1
            if status == 7:
                break
        if status != 0:
            io[0] = status
            io[1] = n
            io[3] = ne
            io[2] = head
            return
        if fired == 0:
            io[5] += 1
        head += 1
        if store_edges:
            offsets[head] = ne
        done += 1
    else:
        io[0] = 0
    io[1] = n
    io[2] = head
    io[3] = ne


# ---------------------------------------------------------------- count-only search
@njit(cache=True)
def set_insert(table, key, W):
    """Insert ``key`` into a key-inline hash set; True if it was new.

    Slots hold the packed words themselves (word 0 equal to all ones marks an
    empty slot; the caller keeps that one key aside), so a probe costs one
    memory access and no index indirection.
    """
    mask = np.uint64(table.shape[0] - 1)
    slot = _hash(key, W) & mask
    while True:
        if table[slot, 0] == EMPTY:
            for w in range(W):
                table[slot, w] = key[w]
            return True
        same = True
        for w in range(W):
            if table[slot, w] != key[w]:
                same = False
                break
        if same:
            return False
        slot = (slot + np.uint64(1)) & mask


@njit(cache=True)
def set_rehash(old, new):
    W = old.shape[1]
    key = np.zeros(W, dtype=np.uint64)
    for i in range(old.shape[0]):
        if old[i, 0] != EMPTY:
            for w in range(W):
                key[w] = old[i, w]
            set_insert(new, key, W)


@njit(cache=True)
def count_level_safe(cur, ncur, nxt, table, pre, post, inh, cap1, io, budget, KW):
    """Expand ``cur[io[1]:ncur]`` into ``nxt`` (1-bit fields, count only).

    Only the first ``KW`` words (the places no P-invariant implies) go into
    the set; the frontiers keep whole markings.  Successors are generated a
    block of states at a time and their table slots touched before the
    inserts, so that the memory accesses of a block overlap.

    ``io`` = ``[status, pos, n_next, n_in_table, n_edges, deadlocks, special, aux]``;
    status 0 level done, 1 budget, 2 ``nxt`` full, 3 table too full, 5 overflow.
    """
    T = pre.shape[0]
    W = pre.shape[1]
    B = max(4, min(256, 16384 // max(T, 1)))
    pos = io[1]
    nn = io[2]
    nt = io[3]
    ne = io[4]
    dl = io[5]
    buf = np.zeros((B * T, W), dtype=np.uint64)
    slots = np.zeros(B * T, dtype=np.uint64)
    key = np.zeros(W, dtype=np.uint64)
    tsize = table.shape[0]
    tmask = np.uint64(tsize - 1)
    done = 0
    acc = np.uint64(0)
    io[0] = 0
    while pos < ncur:
        if nn + B * T > nxt.shape[0]:
            io[0] = 2
            break
        if (nt + B * T) * 4 > tsize * 3:
            io[0] = 3
            break
        if done >= budget:
            io[0] = 1
            break
        end = min(ncur, pos + B)
        nb = 0
        for q in range(pos, end):
            fired = 0
            for t in range(T):
                ok = True
                for w in range(W):
                    m = cur[q, w]
                    if (m & pre[t, w]) != pre[t, w] or (m & inh[t, w]) != 0:
                        ok = False
                        break
                if not ok:
                    continue
                for w in range(W):
                    m = cur[q, w]
                    clash = (m & ~pre[t, w]) & post[t, w]
                    if clash != 0 and (clash & cap1[t, w]) != 0:
                        ok = False
                        break
                if not ok:
                    continue
                for w in range(W):
                    m = cur[q, w]
                    if ((m & ~pre[t, w]) & post[t, w]) != 0:
                        ok = False
                if not ok:
                    io[0] = 5
                    io[7] = t
                    return
                fired += 1
                for w in range(W):
                    buf[nb, w] = (cur[q, w] & ~pre[t, w]) | post[t, w]
                slots[nb] = _hash(buf[nb], KW) & tmask
                nb += 1
            if fired == 0:
                dl += 1
        for i in range(nb):
            acc ^= table[slots[i], 0]
        ne += nb
        for i in range(nb):
            for w in range(W):
                key[w] = buf[i, w]
            if key[0] == EMPTY:
                if io[6] == 0:
                    io[6] = 1
                    nt += 1
                    for w in range(W):
                        nxt[nn, w] = key[w]
                    nn += 1
                continue
            if set_insert(table, key, KW):
                nt += 1
                for w in range(W):
                    nxt[nn, w] = key[w]
                nn += 1
        done += end - pos
        pos = end
    io[1] = pos
    io[2] = nn
    io[3] = nt
    io[4] = ne
    io[5] = dl
    io[7] = np.int64(acc & np.uint64(1))
