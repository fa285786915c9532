"""Karp–Miller coverability for unbounded nets: which places grow without limit.

Examples
--------
>>> from petri.examples import counter_net, mutex_net
>>> coverability(counter_net())["unbounded"]
['count']
>>> coverability(mutex_net())["unbounded"]
[]
"""

from __future__ import annotations

import math
from collections import deque

from .errors import PetriError, StateSpaceLimit
from .net import Net

__all__ = ["OMEGA", "coverability"]

OMEGA = math.inf


def coverability(net: Net, max_nodes: int = 200_000) -> dict:
    """The Karp–Miller coverability graph, summarised.

    Returns ``{"nodes", "edges", "unbounded": [place…], "bounds": {place: int or "ω"},
    "omega_markings": first few ω-markings as dicts}``.

    Raises
    ------
    PetriError
        For nets with inhibitor arcs or capacities (not monotone: the
        construction would be unsound).
    StateSpaceLimit
        Beyond ``max_nodes`` nodes.

    Notes
    -----
    Breadth-first construction of the coverability tree, with nodes equal to
    an already built one merged (the coverability *graph*).  A new marking
    that strictly covers an ancestor on its tree path gets ω in every place
    where it is larger (acceleration).  A place is unbounded iff some node
    holds ω there.  Worst-case cost is not primitive recursive; usual nets
    are small.
    """
    if net.has_inhibitors or net.has_capacities:
        raise PetriError("Karp–Miller coverability needs a net without inhibitor arcs and capacities")
    pre = [[int(x) for x in net.pre[:, t]] for t in range(len(net.transitions))]
    inc = [[int(x) for x in net.incidence[:, t]] for t in range(len(net.transitions))]
    m0 = tuple(float(x) for x in net.initial_marking)
    nodes = {m0: 0}
    parent = [-1]
    marks = [m0]
    edges = 0
    q = deque([0])
    while q:
        i = q.popleft()
        m = marks[i]
        for t in range(len(pre)):
            if any(m[p] < pre[t][p] for p in range(len(m))):
                continue
            nm = [m[p] + inc[t][p] for p in range(len(m))]
            a = i
            while a >= 0:
                am = marks[a]
                if all(x >= y for x, y in zip(nm, am)) and any(x > y for x, y in zip(nm, am)):
                    nm = [OMEGA if x > y else x for x, y in zip(nm, am)]
                a = parent[a]
            nm = tuple(nm)
            edges += 1
            if nm not in nodes:
                if len(marks) >= max_nodes:
                    raise StateSpaceLimit(max_nodes, len(marks))
                nodes[nm] = len(marks)
                marks.append(nm)
                parent.append(i)
                q.append(nodes[nm])
    names = net.place_names
    bounds = {}
    for p, n in enumerate(names):
        hi = max(m[p] for m in marks)
        bounds[n] = "ω" if hi == OMEGA else int(hi)
    omega = [{n: ("ω" if x == OMEGA else int(x)) for n, x in zip(names, m) if x}
             for m in marks if OMEGA in m][:5]
    return {"nodes": len(marks), "edges": edges,
            "unbounded": [n for n in names if bounds[n] == "ω"], "bounds": bounds,
            "omega_markings": omega}
