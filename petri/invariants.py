"""P-invariants of a net as an exact integer basis of the null space of Cᵀ.

A P-invariant is an integer vector ``y`` with ``yᵀ·C = 0`` (``C`` the
incidence matrix, places × transitions): every firing keeps ``y·m`` constant,
so every reachable marking satisfies ``y·m = y·m₀``.  A marking that breaks
one was not reached by the firing rule (a bug, a corrupted state, a bad
hand-edit), which is how a run-time interpreter of the net can notice one.

Notes
-----
The basis is the rational null space of ``Cᵀ`` by Gauss–Jordan elimination
in exact fractions (cost O(|P|²·|T|)), each vector scaled to coprime
integers.  Any basis will do for the check: a marking satisfies every
invariant exactly when it satisfies the basis.  Unlike the minimal
semi-positive invariants of :func:`petri.structural.p_invariants` (possibly
exponentially many), a basis has at most |P| vectors and is always complete.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("toggle", [Place("a"), Place("b")],
...           [Transition("ab", inputs=["a"], outputs=["b"]),
...            Transition("ba", inputs=["b"], outputs=["a"])], initial={"a": 1})
>>> p_invariant_basis(net)
[(1, 1)]
>>> broken_invariants(net, (1, 1))
[((1, 1), 2, 1)]
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd

__all__ = ["p_invariant_basis", "broken_invariants"]


def p_invariant_basis(net) -> list[tuple[int, ...]]:
    """An integer basis of the P-invariants (null space of ``Cᵀ``), positive-leading."""
    c = net.incidence  # places × transitions
    n_p, n_t = c.shape
    # rows of A = transitions, columns = places: solve A·y = 0
    a = [[Fraction(int(c[p, t])) for p in range(n_p)] for t in range(n_t)]
    pivots = []
    row = 0
    for col in range(n_p):
        pr = next((r for r in range(row, n_t) if a[r][col] != 0), None)
        if pr is None:
            continue
        a[row], a[pr] = a[pr], a[row]
        piv = a[row][col]
        a[row] = [v / piv for v in a[row]]
        for r in range(n_t):
            if r != row and a[r][col] != 0:
                f = a[r][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[row])]
        pivots.append(col)
        row += 1
        if row == n_t:
            break
    free = [j for j in range(n_p) if j not in pivots]
    basis = []
    for fj in free:
        y = [Fraction(0)] * n_p
        y[fj] = Fraction(1)
        for r, pc in enumerate(pivots):
            y[pc] = -a[r][fj]
        den = 1
        for v in y:
            den = den * v.denominator // gcd(den, v.denominator)
        ints = [int(v * den) for v in y]
        g = 0
        for v in ints:
            g = gcd(g, abs(v))
        ints = [v // g for v in ints]
        lead = next(v for v in ints if v)
        if lead < 0:
            ints = [-v for v in ints]
        basis.append(tuple(ints))
    return basis


def broken_invariants(net, marking, basis=None) -> list[tuple[tuple[int, ...], int, int]]:
    """The invariants ``marking`` breaks, as ``(y, y·m, y·m₀)`` triples (empty when sound)."""
    basis = p_invariant_basis(net) if basis is None else basis
    m0 = net.initial_marking
    out = []
    for y in basis:
        got = sum(a * b for a, b in zip(y, marking))
        want = sum(a * b for a, b in zip(y, m0))
        if got != want:
            out.append((y, got, want))
    return out
