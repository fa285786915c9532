"""Structural analysis: invariants, siphons and traps, free choice, Commoner.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("toggle", [Place("a"), Place("b")],
...           [Transition("ab", inputs=["a"], outputs=["b"]),
...            Transition("ba", inputs=["b"], outputs=["a"])], initial={"a": 1})
>>> p_invariants(net)
[{'a': 1, 'b': 1}]
>>> t_invariants(net)
[{'ab': 1, 'ba': 1}]
>>> minimal_siphons(net), minimal_traps(net)
([['a', 'b']], [['a', 'b']])
>>> commoner(net)["holds"]
True
"""

from __future__ import annotations

import weakref
from math import gcd

import numpy as np

from .errors import PetriError
from .net import Net

__all__ = [
    "semiflows", "net_semiflows", "p_invariants", "t_invariants", "structural_bounds", "is_covered_by_p_invariants",
    "siphons", "minimal_siphons", "minimal_traps", "max_trap_in", "is_free_choice", "commoner",
    "is_state_machine", "is_marked_graph", "StructuralLimit",
]


class StructuralLimit(PetriError):
    """An enumeration (semiflows, siphons) grew beyond its configured limit."""


def _normalise(row: np.ndarray) -> np.ndarray:
    g = 0
    for x in row:
        if x:
            g = gcd(g, int(x))
    return row // g if g > 1 else row


def semiflows(c: np.ndarray, limit: int = 20000) -> list[np.ndarray]:
    """Minimal-support non-negative integer solutions ``y ≥ 0, y ≠ 0`` of ``yᵀ C = 0``.

    Parameters
    ----------
    c : ndarray, shape (n, m)
        Rows are the unknowns (places for P-semiflows).
    limit : int
        Abort with :class:`StructuralLimit` when the working set exceeds it.

    Notes
    -----
    The Farkas algorithm with the Martínez–Silva minimal-support pruning:
    columns of ``C`` are cancelled one by one by non-negative combinations of
    pairs of rows with opposite signs; rows whose support contains another
    row's support are dropped.  Exponential in the worst case, usually fast.
    Rows are sparse (``{index: coefficient}``), so memory follows the number
    of arcs, not ``n²``: a ring of 2,000 places needs a few megabytes.
    """
    c = np.asarray(c, dtype=np.int64)
    n, m = c.shape
    rows: list[tuple[dict, dict, frozenset]] = []
    nz_rows, nz_cols = np.nonzero(c)
    cdicts: list[dict] = [{} for _ in range(n)]
    for i, j in zip(nz_rows.tolist(), nz_cols.tolist()):
        cdicts[i][j] = int(c[i, j])
    rows = [(cdicts[i], {i: 1}, frozenset((i,))) for i in range(n)]
    for j in range(m):
        zero, pos, neg = [], [], []
        for r in rows:
            v = r[0].get(j, 0)
            (zero if v == 0 else pos if v > 0 else neg).append(r)
        if not pos and not neg:
            continue
        new = []
        for a in pos:
            for b in neg:
                new.append(_combine(a, b, j))
        rows = _minimal_support_split(zero, new)
        if len(rows) > limit:
            raise StructuralLimit(f"more than {limit} candidate semiflows")
    out = []
    for _, y, _ in rows:
        v = np.zeros(n, dtype=np.int64)
        for i, k in y.items():
            v[i] = k
        out.append(_normalise(v))
    return out


def _combine(a, b, j):
    """The non-negative combination of rows ``a`` (``c_j > 0``) and ``b`` (``c_j < 0``) cancelling column j."""
    ka, kb = -b[0][j], a[0][j]
    g = gcd(ka, kb)
    ka //= g
    kb //= g
    cc: dict = {}
    for k, v in a[0].items():
        cc[k] = ka * v
    for k, v in b[0].items():
        w = cc.get(k, 0) + kb * v
        if w:
            cc[k] = w
        else:
            cc.pop(k, None)
    cc.pop(j, None)
    y: dict = {}
    for k, v in a[1].items():
        y[k] = ka * v
    for k, v in b[1].items():
        y[k] = y.get(k, 0) + kb * v
    g2 = 0
    for v in cc.values():
        g2 = gcd(g2, v)
    for v in y.values():
        g2 = gcd(g2, v)
    if g2 > 1:
        cc = {k: v // g2 for k, v in cc.items()}
        y = {k: v // g2 for k, v in y.items()}
    if max(abs(v) for v in y.values()) > 2 ** 40:
        raise StructuralLimit("semiflow coefficients grew beyond 2^40")
    return cc, y, frozenset(y)


def _minimal_support_split(zero, new):
    """Keep the rows whose support contains no other row's support (and one row per support).

    ``zero`` rows are already minimal among themselves, so each is compared
    with the new rows only; new rows are compared with every kept row.  A kept
    support can lie inside ``s`` only if each of its indices is in ``s``: kept
    supports are indexed (as bit masks) by their index the fewest rows share,
    so each row is compared with the supports indexed under its own indices
    alone, not with every kept row.
    """
    if not new:
        return zero
    tagged = [(r, False) for r in zero] + [(r, True) for r in new]
    tagged.sort(key=lambda x: len(x[0][2]))
    kept, seen = [], set()
    freq: dict[int, int] = {}
    for r, _ in tagged:
        for i in r[2]:
            freq[i] = freq.get(i, 0) + 1
    by_min_new: dict[int, list[int]] = {}       # rarest index -> masks of kept new rows
    by_min_all: dict[int, list[int]] = {}       # ... of every kept row
    for r, is_new in tagged:
        s = r[2]
        if s in seen:
            continue
        bits = 0
        for i in s:
            bits |= 1 << i
        against = by_min_all if is_new else by_min_new
        if any(k & bits == k for e in s for k in against.get(e, ())):
            continue
        seen.add(s)
        kept.append(r)
        lo = min(s, key=lambda i: (freq[i], i))
        by_min_all.setdefault(lo, []).append(bits)
        if is_new:
            by_min_new.setdefault(lo, []).append(bits)
    return kept


_CACHE: "weakref.WeakKeyDictionary[Net, dict]" = weakref.WeakKeyDictionary()


def net_semiflows(net: Net, limit: int = 300) -> list[np.ndarray]:
    """P-semiflows of ``net`` (cached per net; ``[]`` when the search exceeds ``limit``)."""
    memo = _CACHE.setdefault(net, {})
    if limit not in memo:
        try:
            memo[limit] = semiflows(net.incidence, limit)
        except StructuralLimit:
            memo[limit] = []
    return memo[limit]


def p_invariants(net: Net, limit: int = 20000) -> list[dict[str, int]]:
    """Minimal semi-positive P-invariants ``y`` (``yᵀ C = 0``) as ``{place: weight}``."""
    ys = semiflows(net.incidence, limit)
    names = net.place_names
    out = [{names[i]: int(v) for i, v in enumerate(y) if v} for y in ys]
    return sorted(out, key=lambda d: [net.place_index[k] for k in d])


def t_invariants(net: Net, limit: int = 20000) -> list[dict[str, int]]:
    """Minimal semi-positive T-invariants ``x`` (``C x = 0``) as ``{transition: count}``."""
    xs = semiflows(net.incidence.T, limit)
    names = net.transition_names
    out = [{names[i]: int(v) for i, v in enumerate(x) if v} for x in xs]
    return sorted(out, key=lambda d: [net.transition_index[k] for k in d])


def structural_bounds(net: Net, limit: int = 300) -> list[int | None]:
    """An upper bound per place from capacities and P-invariants (``None``: unknown).

    A P-invariant ``y`` gives ``m(p) ≤ y·m0 / y(p)`` for every reachable ``m``;
    a place whose every incidence is ``≤ 0`` stays at or below ``m0(p)``.
    """
    m0 = np.array(net.initial_marking, dtype=np.int64)
    bounds: list[int | None] = [p.capacity for p in net.places]
    # a place no transition adds to never exceeds its initial tokens
    for p in np.flatnonzero((net.incidence <= 0).all(axis=1)):
        if bounds[p] is None or m0[p] < bounds[p]:
            bounds[p] = int(m0[p])
    for y in net_semiflows(net, limit):
        tot = int(y @ m0)
        for p in np.flatnonzero(y):
            b = tot // int(y[p])
            if bounds[p] is None or b < bounds[p]:
                bounds[p] = b
    return bounds


def is_covered_by_p_invariants(net: Net) -> bool:
    """Whether every place lies in the support of some P-invariant (the net is then bounded)."""
    return all(b is not None for b in structural_bounds(net))


# ---------------------------------------------------------------- siphons and traps
def _pre_post_sets(net: Net):
    pre = net.pre > 0
    post = net.post > 0
    return pre, post


def siphons(net: Net, limit: int = 5000, *, _trap: bool = False) -> list[list[str]]:
    """Minimal siphons (``•S ⊆ S•``), as lists of place names.

    Notes
    -----
    Branching search from each place: while some transition puts tokens into
    ``S`` without taking any from it, add one of its input places (one branch
    per choice); afterwards keep only the inclusion-minimal sets.  With
    ``_trap`` the roles of inputs and outputs swap (traps: ``S• ⊆ •S``).
    """
    pre, post = _pre_post_sets(net)
    if _trap:
        pre, post = post, pre
    P, T = pre.shape
    found: set[frozenset] = set()
    visited: set[frozenset] = set()
    budget = [limit * 20]

    def grow(s: frozenset):
        if s in visited:
            return
        visited.add(s)
        budget[0] -= 1
        if budget[0] < 0:
            raise StructuralLimit(f"siphon search exceeded {limit * 20} steps")
        if any(f <= s for f in found):
            return
        idx = sorted(s)
        into = post[idx].any(axis=0)
        outof = pre[idx].any(axis=0)
        bad = np.flatnonzero(into & ~outof)
        if bad.size == 0:
            found.add(s)
            return
        t = bad[0]
        for p in np.flatnonzero(pre[:, t]):
            grow(s | {int(p)})

    for p in range(P):
        grow(frozenset([p]))
        if len(found) > limit:
            raise StructuralLimit(f"more than {limit} siphons")
    minimal = [s for s in found if not any(o < s for o in found)]
    names = net.place_names
    out = [[names[i] for i in sorted(s)] for s in minimal]
    return sorted(out, key=lambda s: (len(s), [net.place_index[n] for n in s]))


def minimal_siphons(net: Net, limit: int = 5000) -> list[list[str]]:
    """Minimal siphons: once empty, they stay empty."""
    return siphons(net, limit)


def minimal_traps(net: Net, limit: int = 5000) -> list[list[str]]:
    """Minimal traps (``S• ⊆ •S``): once marked, they stay marked."""
    return siphons(net, limit, _trap=True)


def max_trap_in(net: Net, places) -> list[str]:
    """The largest trap contained in ``places`` (possibly empty)."""
    pre, post = _pre_post_sets(net)
    s = {net.place_index[p] for p in places}
    changed = True
    while changed:
        changed = False
        for p in sorted(s):
            for t in np.flatnonzero(pre[p]):
                if not any(post[q, t] for q in s):
                    s.discard(p)
                    changed = True
                    break
    return [net.place_names[i] for i in sorted(s)]


def is_free_choice(net: Net) -> bool:
    """Free choice (extended): transitions sharing an input place have equal presets."""
    pre = net.pre > 0
    for p in range(pre.shape[0]):
        ts = np.flatnonzero(pre[p])
        for a in ts[1:]:
            if not np.array_equal(pre[:, a], pre[:, ts[0]]):
                return False
    return True


def is_state_machine(net: Net) -> bool:
    """Every transition has exactly one input and one output place (weight 1)."""
    return bool(((net.pre.sum(axis=0) == 1) & (net.post.sum(axis=0) == 1)).all())


def is_marked_graph(net: Net) -> bool:
    """Every place has exactly one input and one output transition (weight 1)."""
    return bool(((net.pre.sum(axis=1) == 1) & (net.post.sum(axis=1) == 1)).all())


def commoner(net: Net, limit: int = 5000) -> dict:
    """Commoner's condition: every minimal siphon contains an initially marked trap.

    For a free-choice net it holds exactly when the net is live (Commoner,
    Hack).  Returns ``{"free_choice", "holds", "siphons": [{"siphon", "trap",
    "marked"}], "live": bool or None}``; ``live`` is ``None`` when the net is
    not free choice (for an ordinary net the condition then still implies
    deadlock freedom, but not liveness).
    """
    m0 = net.initial
    rows = []
    for s in minimal_siphons(net, limit):
        trap = max_trap_in(net, s)
        marked = any(m0.get(p, 0) > 0 for p in trap)
        rows.append({"siphon": s, "trap": trap, "marked": marked})
    holds = all(r["marked"] for r in rows)
    fc = is_free_choice(net) and net.is_ordinary
    return {"free_choice": fc, "holds": holds, "siphons": rows, "live": holds if fc else None}
