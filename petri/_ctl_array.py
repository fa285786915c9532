"""CTL satisfaction sets on a :class:`petri.fast.ReachabilityGraph`: boolean arrays and
compiled fixpoints (numpy, numba).  :mod:`petri.ctl` uses them for the compiled engine's
graphs and :mod:`petri._ctl_plain` for the plain graphs of small nets.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# ---------------------------------------------------------------- fixpoints (compiled)
@njit(cache=True)
def _eu(rev_off, rev_src, a, b):
    n = a.shape[0]
    z = b.copy()
    stack = np.empty(n, dtype=np.int64)
    top = 0
    for s in range(n):
        if z[s]:
            stack[top] = s
            top += 1
    while top > 0:
        top -= 1
        s = stack[top]
        for k in range(rev_off[s], rev_off[s + 1]):
            p = rev_src[k]
            if not z[p] and a[p]:
                z[p] = True
                stack[top] = p
                top += 1
    return z


@njit(cache=True)
def _eu_masked(rev_off, rev_src, rev_ok, a, b):
    """E[a U b] along the edges with ``rev_ok`` (indexed like ``rev_src``)."""
    n = a.shape[0]
    z = b.copy()
    stack = np.empty(n, dtype=np.int64)
    top = 0
    for s in range(n):
        if z[s]:
            stack[top] = s
            top += 1
    while top > 0:
        top -= 1
        s = stack[top]
        for k in range(rev_off[s], rev_off[s + 1]):
            p = rev_src[k]
            if rev_ok[k] and not z[p] and a[p]:
                z[p] = True
                stack[top] = p
                top += 1
    return z


@njit(cache=True)
def _eg(offsets, dst, rev_off, rev_src, a):
    """Greatest fixpoint Z = a ∧ (EX Z ∨ deadlock) by successor counting."""
    n = a.shape[0]
    z = a.copy()
    cnt = np.zeros(n, dtype=np.int64)
    for s in range(n):
        for k in range(offsets[s], offsets[s + 1]):
            if a[dst[k]]:
                cnt[s] += 1
    stack = np.empty(n, dtype=np.int64)
    top = 0
    for s in range(n):
        if z[s] and cnt[s] == 0 and offsets[s + 1] > offsets[s]:
            z[s] = False
            stack[top] = s
            top += 1
    while top > 0:
        top -= 1
        s = stack[top]
        for k in range(rev_off[s], rev_off[s + 1]):
            p = rev_src[k]
            cnt[p] -= 1
            if z[p] and cnt[p] == 0:
                z[p] = False
                stack[top] = p
                top += 1
    return z


# ---------------------------------------------------------------- evaluation
class _Ctx:
    def __init__(self, g):
        self.g = g
        self.n = g.num_states
        self.src = g.sources()
        order = np.argsort(g.dst, kind="stable")
        self.rev_order = order
        self.rev_src = self.src[order]
        self.rev_off = np.zeros(self.n + 1, dtype=np.int64)
        np.cumsum(np.bincount(g.dst, minlength=self.n), out=self.rev_off[1:])
        self.memo = {}
        net = g.net
        self.label_of = np.array([t.signal for t in net.transitions], dtype=object)

    def ones(self):
        return np.ones(self.n, bool)

    @staticmethod
    def first(z) -> int:
        return int(np.flatnonzero(z)[0])

    def trans_ids(self, name):
        net = self.g.net
        ids = [i for i, t in enumerate(net.transitions) if t.name == name or t.label == name]
        return np.array(ids, dtype=np.int64)

    def edge_mask(self, label):
        if label is None:
            return None
        if label.startswith("!"):
            return ~np.isin(self.g.trans, self.trans_ids(label[1:]))
        return np.isin(self.g.trans, self.trans_ids(label))

    def ex(self, z, label=None):
        ok = z[self.g.dst]
        m = self.edge_mask(label)
        if m is not None:
            ok = ok & m
        return np.bincount(self.src[ok], minlength=self.n) > 0

    def sat(self, f):
        key = f
        if key in self.memo:
            return self.memo[key]
        r = self._sat(f)
        self.memo[key] = r
        return r

    def _sat(self, f):
        op, g, n = f[0], self.g, self.n
        if op == "true":
            return np.ones(n, bool)
        if op == "false":
            return np.zeros(n, bool)
        if op == "deadlock":
            return g.out_degree() == 0
        if op == "enabled":
            ids = np.concatenate([self.trans_ids(x) for x in f[1]])
            ok = np.isin(g.trans, ids)
            return np.bincount(self.src[ok], minlength=n) > 0
        if op == "cmp":
            lhs, rhs = self._expr(f[1]), self._expr(f[3])
            return {">=": np.greater_equal, "<=": np.less_equal, "==": np.equal,
                    "!=": np.not_equal, ">": np.greater, "<": np.less}[f[2]](lhs, rhs)
        if op == "not":
            return ~self.sat(f[1])
        if op == "and":
            return self.sat(f[1]) & self.sat(f[2])
        if op == "or":
            return self.sat(f[1]) | self.sat(f[2])
        if op == "imp":
            return ~self.sat(f[1]) | self.sat(f[2])
        if op == "EX":
            return self.ex(self.sat(f[2]), f[1])
        if op == "AX":
            return ~self.ex(~self.sat(f[2]), f[1])
        if op == "EU" and len(f) == 4:
            ok = self.edge_mask(f[3])[self.rev_order]
            return _eu_masked(self.rev_off, self.rev_src, ok, self.sat(f[1]), self.sat(f[2]))
        if op == "EU":
            return _eu(self.rev_off, self.rev_src, self.sat(f[1]), self.sat(f[2]))
        if op == "EF":
            return _eu(self.rev_off, self.rev_src, np.ones(n, bool), self.sat(f[1]))
        if op == "AG":
            return ~_eu(self.rev_off, self.rev_src, np.ones(n, bool), ~self.sat(f[1]))
        if op == "EG":
            return _eg(g.offsets, g.dst, self.rev_off, self.rev_src, self.sat(f[1]))
        if op == "AF":
            return ~_eg(g.offsets, g.dst, self.rev_off, self.rev_src, ~self.sat(f[1]))
        if op == "AU":
            a, b = self.sat(f[1]), self.sat(f[2])
            bad = _eu(self.rev_off, self.rev_src, ~b, ~a & ~b)
            return ~(bad | _eg(g.offsets, g.dst, self.rev_off, self.rev_src, ~b))
        raise ValueError(f"unknown operator {op!r}")

    def _expr(self, e):
        cols = [(c, self.g.tokens(name)) for c, name in e[0]]
        # exact: fall back to Python integers when int64 could wrap (coefficients near 2^63)
        top = abs(e[1]) + sum(abs(c) * int(t.max(initial=0)) for c, t in cols)
        dtype = np.int64 if top < 2**62 else object
        out = np.full(self.n, e[1], dtype=dtype)
        for c, t in cols:
            out += c * t.astype(dtype)
        return out
