"""CTL over the reachability graph: a parser, a checker, witnesses and counterexamples.

Syntax (``parse``)::

    φ ::= true | false | deadlock | NAME | expr CMP expr | enabled(NAME, …)
        | !φ | φ & φ | φ | φ | φ -> φ | (φ)
        | EX φ | AX φ | EX[label] φ | AX[label] φ | EF φ | AF φ | EG φ | AG φ
        | E[φ U φ] | A[φ U φ] | E[φ U[a] φ] | E[φ U[!a] φ]
    expr ::= term (+ term)* ;  term ::= INT | NAME | INT * NAME ;  CMP ::= >= <= == != > <

A bare place name ``X8`` means ``X8 >= 1``.  ``enabled(n)`` holds when a
transition named ``n``, or any transition labelled ``n``, is enabled.
``EX[!a]`` and ``E[φ U[!a] ψ]`` restrict the steps to those not labelled
``a`` (``[a]``: only those labelled ``a``), as in action-based CTL.  Paths
are maximal: a path ending in a deadlock is finite, so ``EG φ`` holds in a
deadlock where ``φ`` holds and ``AX φ`` holds vacuously there.

Examples
--------
>>> from petri.examples import mutex_net
>>> from petri.fast import reachability_graph
>>> g = reachability_graph(mutex_net())
>>> check(g, "AG !(crit1 & crit2)").holds
True
>>> r = check(g, "AG !crit2")
>>> r.holds, r.trace
(False, ['enter2'])
>>> check(g, "EF crit1").trace
['enter1']
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from .ctlparse import CTLSyntaxError, names_in, parse, to_text

__all__ = ["CTLSyntaxError", "parse", "to_text", "sat", "check", "CheckResult", "nnf", "names_in"]


def nnf(f, neg=False):
    """Push negations down to atoms (CTL dualities; ``A[a U b]`` negates to
    ``E[!b U (!a & !b)] | EG !b``)."""
    op = f[0]
    if op == "not":
        return nnf(f[1], not neg)
    if op in ("true", "false"):
        return (("false",) if op == "true" else ("true",)) if neg else f
    if op in ("deadlock", "enabled", "cmp"):
        return ("not", f) if neg else f
    if op == "imp":
        return nnf(("or", ("not", f[1]), f[2]), neg)
    if op in ("and", "or"):
        if neg:
            return ("or" if op == "and" else "and", nnf(f[1], True), nnf(f[2], True))
        return (op, nnf(f[1]), nnf(f[2]))
    if op in ("EX", "AX"):
        if neg:
            return ("AX" if op == "EX" else "EX", f[1], nnf(f[2], True))
        return (op, f[1], nnf(f[2]))
    dual = {"EF": "AG", "AG": "EF", "AF": "EG", "EG": "AF"}
    if op in dual:
        return (dual[op], nnf(f[1], True)) if neg else (op, nnf(f[1]))
    if op == "EU" and len(f) == 4:
        g = ("EU", nnf(f[1]), nnf(f[2]), f[3])
        return ("not", g) if neg else g
    if op == "EU":
        if not neg:
            return ("EU", nnf(f[1]), nnf(f[2]))
        a, b = nnf(f[1], True), nnf(f[2], True)
        return ("or", ("AU", b, ("and", a, b)), ("AG", b))
    if op == "AU":
        if not neg:
            return ("AU", nnf(f[1]), nnf(f[2]))
        a, b = nnf(f[1], True), nnf(f[2], True)
        return ("or", ("EU", b, ("and", a, b)), ("EG", b))
    raise ValueError(op)




def _graph(g):
    from .net import Net

    if isinstance(g, Net):
        from .fast import reachability_graph

        return reachability_graph(g)
    return g


def _context(g):
    """The evaluator for ``g``: lists of booleans on a :class:`petri.plaingraph.PlainGraph`
    (no numpy), compiled fixpoints on arrays otherwise."""
    if getattr(g, "engine", None) == "plain":
        from ._ctl_plain import PlainCtx

        return PlainCtx(g)
    from ._ctl_array import _Ctx

    return _Ctx(g)


def sat(g, formula):
    """Boolean vector over the states of ``g`` (a reachability graph, or a net
    to explore first): where ``formula`` holds (a list on a plain graph)."""
    g = _graph(g)
    f = parse(formula, g.net) if isinstance(formula, str) else formula
    return _context(g).sat(f)


# ---------------------------------------------------------------- witnesses
@dataclass
class CheckResult:
    """The verdict at the initial state with an explanation.

    Attributes
    ----------
    holds : bool
    trace : list of str
        Transitions of a counterexample (when the formula fails) or a witness
        (when an existential formula holds); empty when nothing needs showing.
    states : list of int
        The states visited along ``trace`` (one more than transitions).
    loop_start : int or None
        For a lasso, the index in ``states`` where the repeated cycle starts
        (the last state equals ``states[loop_start]``).
    kind : str or None
        ``"counterexample"``, ``"witness"`` or ``None``.
    """

    holds: bool
    trace: list = field(default_factory=list)
    states: list = field(default_factory=list)
    loop_start: int | None = None
    kind: str | None = None


class _Path:
    def __init__(self, start):
        self.states = [start]
        self.trans = []
        self.loop = None

    def extend(self, steps):
        for t, d in steps:
            self.trans.append(t)
            self.states.append(d)


def _bfs_path(ctx, s, allowed, target):
    """Shortest path from ``s`` through ``allowed`` states to a ``target`` state."""
    g = ctx.g
    if target[s]:
        return []
    prev = {s: None}
    q = deque([s])
    while q:
        u = q.popleft()
        for k in range(g.offsets[u], g.offsets[u + 1]):
            v = int(g.dst[k])
            if v in prev:
                continue
            if not (allowed[v] or target[v]):
                continue
            prev[v] = (u, int(g.trans[k]))
            if target[v]:
                steps = []
                while prev[v] is not None:
                    u2, t = prev[v]
                    steps.append((t, v))
                    v = u2
                return steps[::-1]
            q.append(v)
    return None


def _explain(ctx, f, s, path):
    """Append to ``path`` a witness of ``f`` from state ``s`` (assumes ``s ⊨ f``)."""
    op = f[0]
    g = ctx.g
    if op in ("true", "false", "deadlock", "enabled", "cmp", "not"):
        return
    if op == "or":
        _explain(ctx, f[1] if ctx.sat(f[1])[s] else f[2], s, path)
        return
    if op == "and":
        for sub in (f[1], f[2]):
            if sub[0] in ("EX", "EF", "EU", "EG", "or", "and"):
                before = len(path.trans)
                _explain(ctx, sub, s, path)
                if len(path.trans) > before or path.loop is not None:
                    return
        return
    if op == "EX":
        z = ctx.sat(f[2])
        m = ctx.edge_mask(f[1])
        for k in range(g.offsets[s], g.offsets[s + 1]):
            d = int(g.dst[k])
            if z[d] and (m is None or m[k]):
                path.extend([(int(g.trans[k]), d)])
                _explain(ctx, f[2], d, path)
                return
        return
    if op == "EU" and len(f) == 4:
        return  # witnesses of action-restricted until are not drawn
    if op in ("EF", "EU"):
        allowed = ctx.ones() if op == "EF" else ctx.sat(f[1])
        target = ctx.sat(f[1] if op == "EF" else f[2])
        if s == 0 and op == "EF":
            d = ctx.first(target)
            p = g.path_to(d)
            steps = [(int(g.pred_t[v]), v) for v in p[1:]]
        else:
            steps = _bfs_path(ctx, s, allowed, target) or []
        path.extend(steps)
        _explain(ctx, f[1] if op == "EF" else f[2], path.states[-1], path)
        return
    if op == "EG":
        z = ctx.sat(f)
        seen = {s: len(path.states) - 1}
        cur = s
        while True:
            nxt = None
            for k in range(g.offsets[cur], g.offsets[cur + 1]):
                d = int(g.dst[k])
                if z[d]:
                    nxt = (int(g.trans[k]), d)
                    if d in seen:
                        break
            if nxt is None:
                return  # a deadlock ends the maximal path
            path.extend([nxt])
            if nxt[1] in seen:
                path.loop = seen[nxt[1]]
                return
            seen[nxt[1]] = len(path.states) - 1
            cur = nxt[1]
    # universal operators: nothing finite to show


def check(g, formula) -> CheckResult:
    """Check ``formula`` at the initial state of ``g`` and explain the verdict.

    ``g`` is a :class:`~petri.fast.ReachabilityGraph` or a
    :class:`~petri.plaingraph.PlainGraph`, or a net (explored first); ``formula`` a string
    or a parsed tree.

    A failed formula gets a counterexample (a witness of its negation in
    negation normal form: ``AG φ`` fails along a shortest path to a ``¬φ``
    state, ``AF φ`` along a lasso or a path to a deadlock that avoids ``φ``);
    a holding existential formula gets a witness.
    """
    g = _graph(g)
    f = parse(formula, g.net) if isinstance(formula, str) else formula
    ctx = _context(g)
    holds = bool(ctx.sat(f)[0])
    target = nnf(f) if holds else nnf(f, True)
    path = _Path(0)
    _explain(ctx, target, 0, path)
    names = g.net.transition_names
    kind = None
    if path.trans or path.loop is not None:
        kind = "witness" if holds else "counterexample"
    elif not holds:
        kind = "counterexample"
    return CheckResult(holds, [names[t] for t in path.trans], path.states, path.loop, kind)
