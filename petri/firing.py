"""The firing rule.

A transition ``t`` is enabled in marking ``m`` when every input place holds at
least the arc's weight, every inhibitor place holds fewer tokens than the
inhibitor arc's weight, and firing would not push any place over its capacity.
Firing removes the input tokens and adds the output tokens.

:class:`Rule` is that rule compiled once per net (``net.rule``) to index
tables; the functions below, the plain search (:mod:`petri.statespace`) and
the supervisor all fire through it, and the packed kernels of the fast engine
(:mod:`petri.packing`, :mod:`petri._kernels`) are tested against it on
random nets.

Examples
--------
>>> from petri import Net, Place, Transition, enabled, fire
>>> net = Net("pair", [Place("a"), Place("b")],
...           [Transition("go", inputs={"a": 1}, outputs={"b": 1})], initial={"a": 1})
>>> enabled(net, net.initial_marking)
['go']
>>> fire(net, net.initial_marking, "go")
(0, 1)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from .errors import NotEnabled
from .net import Marking, Net

__all__ = ["Rule", "enabled", "is_enabled", "fire", "why_not_enabled", "fire_sequence",
           "successors"]


class Rule:
    """The firing rule of ``net`` compiled to index tables.

    Transitions are given by index; markings are sequences of ints in place
    order.  ``net.rule`` holds the one instance of a net.

    Examples
    --------
    >>> from petri.examples import mutex_net
    >>> r = mutex_net().rule
    >>> m = mutex_net().initial_marking
    >>> r.enabled(m), r.fire(m, 0)
    ([0, 2], (0, 1, 1, 0, 0))
    """

    __slots__ = ("inputs", "inhibitors", "outputs", "capacity_checks", "delta")

    def __init__(self, net: Net):
        idx = net.place_index
        caps = [p.capacity for p in net.places]
        self.inputs, self.inhibitors, self.outputs, self.capacity_checks, self.delta = \
            [], [], [], [], []
        for t in net.transitions:
            ins = tuple((idx[p], w) for p, w in t.inputs)
            outs = tuple((idx[p], w) for p, w in t.outputs)
            d: dict[int, int] = {}
            for i, w in ins:
                d[i] = d.get(i, 0) - w
            for i, w in outs:
                d[i] = d.get(i, 0) + w
            self.inputs.append(ins)
            self.outputs.append(outs)
            self.inhibitors.append(tuple((idx[p], w) for p, w in t.inhibitors))
            self.capacity_checks.append(tuple((i, caps[i], d[i]) for i in dict.fromkeys(i for i, _ in outs)
                                              if caps[i] is not None))
            self.delta.append(tuple((i, k) for i, k in d.items() if k))

    def is_enabled(self, m, t: int) -> bool:
        """Whether transition ``t`` (an index) is enabled in ``m``."""
        for i, w in self.inputs[t]:
            if m[i] < w:
                return False
        for i, w in self.inhibitors[t]:
            if m[i] >= w:
                return False
        for i, cap, d in self.capacity_checks[t]:
            if m[i] + d > cap:
                return False
        return True

    def enabled(self, m) -> list[int]:
        """Indices of the transitions enabled in ``m``, in the net's order."""
        return [t for t in range(len(self.inputs)) if self.is_enabled(m, t)]

    def fire(self, m, t: int) -> Marking:
        """The marking after firing ``t`` in ``m`` (the caller knows it is enabled)."""
        out = list(m)
        for i, k in self.delta[t]:
            out[i] += k
        return tuple(out)


def _as_marking(net: Net, m) -> Marking:
    return net.marking(m) if isinstance(m, Mapping) else tuple(m)


def why_not_enabled(net: Net, m: Sequence[int] | Mapping[str, int], t: str) -> list[str]:
    """The reasons ``t`` cannot fire in ``m`` (empty when it is enabled)."""
    m = _as_marking(net, m)
    tr = net.transition(t)
    idx = net.place_index
    reasons = []
    for p, w in tr.inputs:
        have = m[idx[p]]
        if have < w:
            reasons.append(f"input place {p!r} holds {have} token(s), needs {w}")
    for p, w in tr.inhibitors:
        have = m[idx[p]]
        if have >= w:
            reasons.append(f"inhibitor place {p!r} holds {have} token(s), must hold fewer than {w}")
    if not reasons:
        after = list(m)
        for p, w in tr.inputs:
            after[idx[p]] -= w
        for p, w in tr.outputs:
            after[idx[p]] += w
        for p, w in tr.outputs:
            cap = net.place(p).capacity
            if cap is not None and after[idx[p]] > cap:
                reasons.append(
                    f"output place {p!r} would hold {after[idx[p]]} token(s), over its capacity {cap}"
                )
    return reasons


def is_enabled(net: Net, m, t: str) -> bool:
    """Whether transition ``t`` is enabled in marking ``m``."""
    return net.rule.is_enabled(_as_marking(net, m), net.transition_index[t])


def enabled(net: Net, m) -> list[str]:
    """Names of the transitions enabled in ``m``, in the net's order."""
    m = _as_marking(net, m)
    names = net.transition_names
    return [names[t] for t in net.rule.enabled(m)]


def fire(net: Net, m, t: str) -> Marking:
    """The marking reached by firing ``t`` in ``m``.

    Raises
    ------
    NotEnabled
        With one reason per input place lacking tokens, inhibitor or capacity
        that blocks the firing.
    KeyError
        If ``t`` is not a transition of the net.
    """
    m = _as_marking(net, m)
    if t not in net.transition_index:
        raise KeyError(f"unknown transition {t!r}")
    ti = net.transition_index[t]
    if not net.rule.is_enabled(m, ti):
        raise NotEnabled(t, why_not_enabled(net, m, t))
    return net.rule.fire(m, ti)


def fire_sequence(net: Net, trace, m=None) -> list[Marking]:
    """Fire a sequence of transitions from ``m`` (default: the initial marking).

    Returns the list of markings visited, starting with ``m``.
    """
    cur = net.initial_marking if m is None else _as_marking(net, m)
    out = [cur]
    for t in trace:
        cur = fire(net, cur, t)
        out.append(cur)
    return out


def successors(net: Net, m):
    """Yield ``(transition_name, next_marking)`` for every enabled transition."""
    m = _as_marking(net, m)
    for name in enabled(net, m):
        yield name, fire(net, m, name)
