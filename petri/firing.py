"""The firing rule.

A transition ``t`` is enabled in marking ``m`` when every input place holds at
least the arc's weight, every inhibitor place holds fewer tokens than the
inhibitor arc's weight, and firing would not push any place over its capacity.
Firing removes the input tokens and adds the output tokens.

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

from typing import Mapping, Sequence

from .errors import NotEnabled
from .net import Marking, Net

__all__ = ["enabled", "is_enabled", "fire", "why_not_enabled", "fire_sequence", "successors"]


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
    return not why_not_enabled(net, m, t)


def enabled(net: Net, m) -> list[str]:
    """Names of the transitions enabled in ``m``, in the net's order."""
    m = _as_marking(net, m)
    return [t.name for t in net.transitions if not why_not_enabled(net, m, t.name)]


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
    reasons = why_not_enabled(net, m, t)
    if reasons:
        raise NotEnabled(t, reasons)
    tr = net.transition(t)
    idx = net.place_index
    out = list(m)
    for p, w in tr.inputs:
        out[idx[p]] -= w
    for p, w in tr.outputs:
        out[idx[p]] += w
    return tuple(out)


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
