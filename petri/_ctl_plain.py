"""CTL satisfaction sets on a :class:`petri.plaingraph.PlainGraph`, in plain Python.

The same fixpoints as :mod:`petri._ctl_array` (backward search for ``E[a U b]``, successor
counting for ``EG``, a deadlock ending a maximal path), on lists of booleans: a small
net's properties are checked without numpy or numba.  ``tests/petri/test_plaingraph.py``
compares both on every property of the shipped and the MCC nets.
"""

from __future__ import annotations

import operator

_CMP = {">=": operator.ge, "<=": operator.le, "==": operator.eq, "!=": operator.ne,
        ">": operator.gt, "<": operator.lt}


class PlainCtx:
    """The evaluator :func:`petri.ctl.check` uses on a plain graph (the interface of
    :class:`petri._ctl_array._Ctx`: ``sat``, ``edge_mask``, ``ones``, ``first``)."""

    def __init__(self, g):
        self.g = g
        self.n = n = g.num_states
        self.src = g.sources()
        rev = [[] for _ in range(n)]  # per state: the edges into it
        for k, d in enumerate(g.dst):
            rev[d].append(k)
        self.rev = rev
        self.memo = {}

    def ones(self):
        return [True] * self.n

    @staticmethod
    def first(z) -> int:
        return next(i for i, x in enumerate(z) if x)

    def trans_ids(self, name):
        return {i for i, t in enumerate(self.g.net.transitions)
                if t.name == name or t.label == name}

    def edge_mask(self, label):
        if label is None:
            return None
        neg = label.startswith("!")
        ids = self.trans_ids(label[1:] if neg else label)
        return [(t in ids) != neg for t in self.g.trans]

    def ex(self, z, label=None):
        out = [False] * self.n
        m = self.edge_mask(label)
        for k, (s, d) in enumerate(zip(self.src, self.g.dst)):
            if z[d] and (m is None or m[k]):
                out[s] = True
        return out

    def sat(self, f):
        if f in self.memo:
            return self.memo[f]
        r = self.memo[f] = self._sat(f)
        return r

    def _eu(self, a, b, ok=None):
        z = list(b)
        stack = [s for s in range(self.n) if z[s]]
        src, rev = self.src, self.rev
        while stack:
            for k in rev[stack.pop()]:
                p = src[k]
                if not z[p] and a[p] and (ok is None or ok[k]):
                    z[p] = True
                    stack.append(p)
        return z

    def _eg(self, a):
        g, n = self.g, self.n
        off, dst, src, rev = g.offsets, g.dst, self.src, self.rev
        z = list(a)
        cnt = [sum(1 for k in range(off[s], off[s + 1]) if a[dst[k]]) for s in range(n)]
        stack = []
        for s in range(n):
            if z[s] and cnt[s] == 0 and off[s + 1] > off[s]:
                z[s] = False
                stack.append(s)
        while stack:
            for k in rev[stack.pop()]:
                p = src[k]
                cnt[p] -= 1
                if z[p] and cnt[p] == 0:
                    z[p] = False
                    stack.append(p)
        return z

    def _sat(self, f):
        op, g, n = f[0], self.g, self.n
        if op == "true":
            return [True] * n
        if op == "false":
            return [False] * n
        if op == "deadlock":
            off = g.offsets
            return [off[s + 1] == off[s] for s in range(n)]
        if op == "enabled":
            ids = set().union(*(self.trans_ids(x) for x in f[1]))
            out = [False] * n
            for s, t in zip(self.src, g.trans):
                if t in ids:
                    out[s] = True
            return out
        if op == "cmp":
            return list(map(_CMP[f[2]], self._expr(f[1]), self._expr(f[3])))
        if op == "not":
            return [not x for x in self.sat(f[1])]
        if op == "and":
            return [x and y for x, y in zip(self.sat(f[1]), self.sat(f[2]))]
        if op == "or":
            return [x or y for x, y in zip(self.sat(f[1]), self.sat(f[2]))]
        if op == "imp":
            return [not x or y for x, y in zip(self.sat(f[1]), self.sat(f[2]))]
        if op == "EX":
            return self.ex(self.sat(f[2]), f[1])
        if op == "AX":
            return [not x for x in self.ex([not x for x in self.sat(f[2])], f[1])]
        if op == "EU" and len(f) == 4:
            return self._eu(self.sat(f[1]), self.sat(f[2]), self.edge_mask(f[3]))
        if op == "EU":
            return self._eu(self.sat(f[1]), self.sat(f[2]))
        if op == "EF":
            return self._eu([True] * n, self.sat(f[1]))
        if op == "AG":
            return [not x for x in self._eu([True] * n, [not x for x in self.sat(f[1])])]
        if op == "EG":
            return self._eg(self.sat(f[1]))
        if op == "AF":
            return [not x for x in self._eg([not x for x in self.sat(f[1])])]
        if op == "AU":
            a, b = self.sat(f[1]), self.sat(f[2])
            nb = [not x for x in b]
            bad = self._eu(nb, [not x and y for x, y in zip(a, nb)])
            eg = self._eg(nb)
            return [not (x or y) for x, y in zip(bad, eg)]
        raise ValueError(f"unknown operator {op!r}")

    def _expr(self, e):
        out = [e[1]] * self.n  # Python ints: exact for any coefficient
        for c, name in e[0]:
            out = [x + c * t for x, t in zip(out, self.g.tokens(name))]
        return out
