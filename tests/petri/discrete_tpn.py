"""An exhaustive discrete-time unfolding of a time Petri net with integer intervals: the
independent reference the state-class graph and the bounded-response checker are compared
with (tests/petri/test_timed.py).

Integer clocks, one tick at a time: a tick is allowed when no enabled transition's clock
would pass its ``lft``; an enabled transition may fire (in zero time) once its clock reaches
its ``eft``.  For closed intervals with integer bounds the integer-time runs reach every
marking the dense-time runs reach, and the longest bounded-response wait is attained at
integer times, so this unfolding must agree with the state classes exactly.  A clock of a
transition without ``lft`` is kept only up to its ``eft`` (beyond it nothing changes).
"""

from __future__ import annotations

from collections import deque

from petri.tctl import holds_at


def explore(tpn, prop=None, cap: int = 60):
    """``(markings, worst)``: every reachable marking, and with ``prop`` the longest wait
    from a position satisfying φ ∧ ¬ψ (first of its stretch) to the next ψ, as an int, or
    ``None`` when the wait can exceed ``cap`` (for ever, or beyond the cap)."""
    ts = tpn.transitions
    for t in ts:
        assert t.eft.denominator == 1 and (t.lft is None or t.lft.denominator == 1)

    def cap_clock(k, c):
        return min(c, int(ts[k].eft)) if ts[k].lft is None else c

    def obs(m, e):
        if prop is None:
            return None
        v = tpn.value(m)
        if holds_at(prop.response, v):
            return None
        if e is not None:
            return e
        return 0 if holds_at(prop.premise, v) else None

    m0 = tpn.initial
    s0 = (m0, tuple(sorted((k, 0) for k in tpn.enabled_set(m0))), obs(m0, None))
    seen, q = {s0}, deque([s0])
    markings, worst = set(), -1
    while q:
        m, clocks, e = q.popleft()
        markings.add(m)
        if e is not None:
            if e > cap:
                return markings, None
            worst = max(worst, e)
        cl = dict(clocks)
        nxt = []
        for k, c in clocks:
            if c >= ts[k].eft:
                inter, new = tpn.fire(m, k)
                ncl = {u: cap_clock(u, cl[u]) for u in cl
                       if tpn.persistent(m, inter, new, k, u)}
                for u in tpn.enabled_set(new):
                    ncl.setdefault(u, 0)
                nxt.append((new, tuple(sorted(ncl.items())), obs(new, e)))
        if all(ts[k].lft is None or c + 1 <= ts[k].lft for k, c in clocks):
            nxt.append((m, tuple(sorted((k, cap_clock(k, c + 1)) for k, c in clocks)),
                        None if e is None else e + 1))
        for s in nxt:
            if s not in seen:
                seen.add(s)
                q.append(s)
    return markings, max(worst, 0)
