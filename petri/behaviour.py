"""Behavioural properties read off the reachability graph.

Deadlocks, bounds and safeness, dead and quasi-live transitions, liveness
(L4, via the terminal strongly connected components), reversibility and
home states.

Examples
--------
>>> from petri.examples import mutex_net, philosophers
>>> from petri.fast import reachability_graph
>>> b = behaviour(reachability_graph(mutex_net()))
>>> b["live"], b["reversible"], b["safe"], b["deadlocks"]
(True, True, True, 0)
>>> behaviour(reachability_graph(philosophers(3)))["live"]
False
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["scc", "terminal_components", "behaviour", "is_live", "home_states"]


@njit(cache=True)
def _tarjan(offsets, dst, n):
    idx = np.full(n, -1, dtype=np.int64)
    low = np.zeros(n, dtype=np.int64)
    onst = np.zeros(n, dtype=np.bool_)
    comp = np.full(n, -1, dtype=np.int64)
    stack = np.empty(n, dtype=np.int64)
    cs_v = np.empty(n, dtype=np.int64)
    cs_k = np.empty(n, dtype=np.int64)
    sp = 0
    counter = 0
    nc = 0
    for r in range(n):
        if idx[r] >= 0:
            continue
        idx[r] = counter
        low[r] = counter
        counter += 1
        stack[sp] = r
        sp += 1
        onst[r] = True
        cs_v[0] = r
        cs_k[0] = offsets[r]
        top = 1
        while top > 0:
            v = cs_v[top - 1]
            k = cs_k[top - 1]
            if k < offsets[v + 1]:
                cs_k[top - 1] = k + 1
                w = dst[k]
                if idx[w] < 0:
                    idx[w] = counter
                    low[w] = counter
                    counter += 1
                    stack[sp] = w
                    sp += 1
                    onst[w] = True
                    cs_v[top] = w
                    cs_k[top] = offsets[w]
                    top += 1
                elif onst[w]:
                    if idx[w] < low[v]:
                        low[v] = idx[w]
            else:
                top -= 1
                if low[v] == idx[v]:
                    while True:
                        sp -= 1
                        x = stack[sp]
                        onst[x] = False
                        comp[x] = nc
                        if x == v:
                            break
                    nc += 1
                if top > 0:
                    u = cs_v[top - 1]
                    if low[v] < low[u]:
                        low[u] = low[v]
    return comp, nc


def scc(g) -> tuple[np.ndarray, int]:
    """Strongly connected components: ``(component of each state, count)`` (Tarjan, O(S+E))."""
    return _tarjan(g.offsets, g.dst.astype(np.int64), g.num_states)


def terminal_components(g):
    """``(comp, ncomp, terminal)``: ``terminal[c]`` is True when no edge leaves component ``c``."""
    comp, nc = scc(g)
    src = g.sources()
    leaving = comp[src] != comp[g.dst]
    terminal = np.ones(nc, dtype=bool)
    terminal[np.unique(comp[src[leaving]])] = False
    return comp, nc, terminal


def home_states(g) -> np.ndarray:
    """States reachable from every reachable state (empty when there is none)."""
    comp, nc, terminal = terminal_components(g)
    ts = np.flatnonzero(terminal)
    if len(ts) != 1:
        return np.zeros(0, dtype=np.int64)
    return np.flatnonzero(comp == ts[0])


def is_live(g) -> bool:
    """L4 liveness: from every reachable marking every transition can fire again.

    Holds iff every terminal strongly connected component contains an edge of
    every transition.
    """
    comp, nc, terminal = terminal_components(g)
    T = len(g.net.transitions)
    src = g.sources()
    for c in np.flatnonzero(terminal):
        inside = comp[src] == c
        if np.unique(g.trans[inside]).size < T:
            return False
    return True


def behaviour(g) -> dict:
    """The behavioural summary of a reachability graph (a JSON-ready dict).

    Keys: ``states``, ``edges``, ``deadlocks`` (count), ``first_deadlock``
    (its shortest trace or ``None``), ``place_bounds``, ``bound``, ``safe``,
    ``dead_transitions``, ``quasi_live``, ``live``, ``non_live_transitions``,
    ``reversible``, ``home_states`` (count), ``initial_is_home``,
    ``terminal_components``.
    """
    net = g.net
    dl = g.deadlocks()
    bounds = g.place_bounds()
    comp, nc, terminal = terminal_components(g)
    src = g.sources()
    T = len(net.transitions)
    non_live = set()
    for c in np.flatnonzero(terminal):
        inside = comp[src] == c
        present = set(np.unique(g.trans[inside]).tolist())
        non_live |= set(range(T)) - present
    ts = np.flatnonzero(terminal)
    home = np.flatnonzero(comp == ts[0]) if len(ts) == 1 else np.zeros(0, dtype=np.int64)
    dead = g.dead_transitions()
    return {
        "states": g.num_states,
        "edges": g.num_edges,
        "deadlocks": len(dl),
        "first_deadlock": g.trace_to(dl[0]) if dl else None,
        "place_bounds": bounds,
        "bound": max(bounds.values()) if bounds else 0,
        "safe": all(v <= 1 for v in bounds.values()),
        "dead_transitions": dead,
        "quasi_live": not dead,
        "live": not non_live,
        "non_live_transitions": [net.transition_names[t] for t in sorted(non_live)],
        "reversible": nc == 1,
        "home_states": int(home.size),
        "initial_is_home": bool(home.size and comp[0] == ts[0]),
        "terminal_components": int(terminal.sum()),
    }
