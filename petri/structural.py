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

from .errors import PetriError
from .net import Net

__all__ = [
    "semiflows", "net_semiflows", "p_invariants", "t_invariants", "structural_bounds", "is_covered_by_p_invariants",
    "siphons", "minimal_siphons", "minimal_traps", "max_trap_in", "is_free_choice", "commoner",
    "is_state_machine", "is_marked_graph", "StructuralLimit",
]


class StructuralLimit(PetriError):
    """An enumeration (semiflows, siphons) grew beyond its configured limit."""


def _normalise(y: dict) -> dict:
    g = 0
    for x in y.values():
        g = gcd(g, x)
    return {i: x // g for i, x in y.items()} if g > 1 else y


def semiflows(c, limit: int = 20000) -> list:
    """Minimal-support non-negative integer solutions ``y ≥ 0, y ≠ 0`` of ``yᵀ C = 0``.

    Parameters
    ----------
    c : ndarray, shape (n, m)
        Rows are the unknowns (places for P-semiflows).  Returns int64 arrays;
        :func:`p_invariants`, :func:`t_invariants` and :func:`structural_bounds`
        run the same algorithm on the net's arcs without numpy (:func:`_semiflow_dicts`).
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
    import numpy as np

    c = np.asarray(c, dtype=np.int64)
    n, m = c.shape
    nz_rows, nz_cols = np.nonzero(c)
    cdicts: list[dict] = [{} for _ in range(n)]
    for i, j in zip(nz_rows.tolist(), nz_cols.tolist()):
        cdicts[i][j] = int(c[i, j])
    out = []
    for y in _semiflow_dicts(cdicts, m, limit):
        v = np.zeros(n, dtype=np.int64)
        for i, k in y.items():
            v[i] = k
        out.append(v)
    return out


def _incidence_rows(net: Net, transpose: bool = False) -> list[dict]:
    """The incidence matrix as sparse rows ``{column: coefficient}``: per place over the
    transitions (per transition over the places with ``transpose``), exact Python ints."""
    rows: list[dict] = [{} for _ in (net.transitions if transpose else net.places)]
    for t, tr in enumerate(net.transitions):
        for arcs, sign in ((tr.outputs, 1), (tr.inputs, -1)):
            for name, w in arcs:
                p = net.place_index[name]
                i, j = (t, p) if transpose else (p, t)
                v = rows[i].get(j, 0) + sign * w
                if v:
                    rows[i][j] = v
                else:
                    rows[i].pop(j, None)
    return rows


def _semiflow_dicts(cdicts: list[dict], m: int, limit: int) -> list[dict]:
    """:func:`semiflows` of the sparse rows ``cdicts`` (``m`` columns), each as
    ``{row: coefficient}`` with coprime coefficients."""
    n = len(cdicts)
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
    return [_normalise(y) for _, y, _ in rows]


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


def _net_semiflow_dicts(net: Net, limit: int = 300) -> list[dict]:
    """P-semiflows of ``net`` as ``{place index: weight}`` (cached per net; ``[]`` when the
    search exceeds ``limit``)."""
    memo = _CACHE.setdefault(net, {})
    if limit not in memo:
        try:
            memo[limit] = _semiflow_dicts(_incidence_rows(net), len(net.transitions), limit)
        except StructuralLimit:
            memo[limit] = []
    return memo[limit]


def net_semiflows(net: Net, limit: int = 300) -> list:
    """P-semiflows of ``net`` as int64 arrays (cached per net; ``[]`` when the search exceeds
    ``limit``)."""
    import numpy as np

    out = []
    for y in _net_semiflow_dicts(net, limit):
        v = np.zeros(len(net.places), dtype=np.int64)
        for i, k in y.items():
            v[i] = k
        out.append(v)
    return out


def _sorted_supports(ys, names, index):
    out = [{names[i]: y[i] for i in sorted(y)} for y in ys]
    return sorted(out, key=lambda d: [index[k] for k in d])


def p_invariants(net: Net, limit: int = 20000) -> list[dict[str, int]]:
    """Minimal semi-positive P-invariants ``y`` (``yᵀ C = 0``) as ``{place: weight}``."""
    ys = _semiflow_dicts(_incidence_rows(net), len(net.transitions), limit)
    return _sorted_supports(ys, net.place_names, net.place_index)


def t_invariants(net: Net, limit: int = 20000) -> list[dict[str, int]]:
    """Minimal semi-positive T-invariants ``x`` (``C x = 0``) as ``{transition: count}``."""
    xs = _semiflow_dicts(_incidence_rows(net, transpose=True), len(net.places), limit)
    return _sorted_supports(xs, net.transition_names, net.transition_index)


def structural_bounds(net: Net, limit: int = 300) -> list[int | None]:
    """An upper bound per place from capacities and P-invariants (``None``: unknown).

    A P-invariant ``y`` gives ``m(p) ≤ y·m0 / y(p)`` for every reachable ``m``;
    a place whose every incidence is ``≤ 0`` stays at or below ``m0(p)``.
    """
    m0 = net.initial_marking
    bounds: list[int | None] = [p.capacity for p in net.places]
    # a place no transition adds to never exceeds its initial tokens
    for p, row in enumerate(_incidence_rows(net)):
        if all(v <= 0 for v in row.values()) and (bounds[p] is None or m0[p] < bounds[p]):
            bounds[p] = m0[p]
    for y in _net_semiflow_dicts(net, limit):
        tot = sum(k * m0[i] for i, k in y.items())
        for p in sorted(y):
            b = tot // y[p]
            if bounds[p] is None or b < bounds[p]:
                bounds[p] = b
    return bounds


def is_covered_by_p_invariants(net: Net) -> bool:
    """Whether every place lies in the support of some P-invariant (the net is then bounded)."""
    return all(b is not None for b in structural_bounds(net))


# ---------------------------------------------------------------- siphons and traps
def _pre_post_sets(net: Net):
    """``(pre, post)``: per transition, the sets of its input and output places (indices)."""
    idx = net.place_index
    pre = [frozenset(idx[p] for p, w in t.inputs if w > 0) for t in net.transitions]
    post = [frozenset(idx[p] for p, w in t.outputs if w > 0) for t in net.transitions]
    return pre, post


def _by_place(sets, P):
    """Per place, the transitions whose set (of :func:`_pre_post_sets`) holds it."""
    out = [set() for _ in range(P)]
    for t, ps in enumerate(sets):
        for p in ps:
            out[p].add(t)
    return out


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
    P = len(net.places)
    takes, puts = _by_place(pre, P), _by_place(post, P)
    inputs = [sorted(ps) for ps in pre]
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
        into = set().union(*(puts[p] for p in s))
        bad = into.difference(*(takes[p] for p in s))
        if not bad:
            found.add(s)
            return
        for p in inputs[min(bad)]:
            grow(s | {p})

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
    takes = _by_place(pre, len(net.places))
    s = {net.place_index[p] for p in places}
    changed = True
    while changed:
        changed = False
        for p in sorted(s):
            for t in sorted(takes[p]):
                if not post[t] & s:
                    s.discard(p)
                    changed = True
                    break
    return [net.place_names[i] for i in sorted(s)]


def is_free_choice(net: Net) -> bool:
    """Free choice (extended): transitions sharing an input place have equal presets."""
    pre, _ = _pre_post_sets(net)
    for ts in _by_place(pre, len(net.places)):
        if len({pre[t] for t in ts}) > 1:
            return False
    return True


def _weights(arcs) -> int:
    return sum(w for _, w in arcs)


def is_state_machine(net: Net) -> bool:
    """Every transition has exactly one input and one output place (weight 1)."""
    return all(_weights(t.inputs) == 1 and _weights(t.outputs) == 1 for t in net.transitions)


def is_marked_graph(net: Net) -> bool:
    """Every place has exactly one input and one output transition (weight 1)."""
    into, out = [0] * len(net.places), [0] * len(net.places)
    for t in net.transitions:
        for arcs, acc in ((t.outputs, into), (t.inputs, out)):
            for p, w in arcs:
                acc[net.place_index[p]] += w
    return all(i == 1 and o == 1 for i, o in zip(into, out))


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
