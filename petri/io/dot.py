"""Graphviz DOT export of a net (places as circles, transitions as boxes).

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("n", [Place("a")], [Transition("t", inputs={"a": 1})], initial={"a": 1})
>>> "digraph" in to_dot(net)
True
>>> 'label="a\\\\n●"' in to_dot(net)          # a line break in the drawing, not a printed backslash-n
True
"""

from __future__ import annotations

from ..net import Net

__all__ = ["to_dot"]


def _q(s: str) -> str:
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _lines(*parts) -> str:
    """A quoted label of several lines: each part escaped, joined by DOT's line break
    (escaping the joined text would print a literal backslash-n)."""
    return "\\n".join(_q(x)[1:-1] for x in parts).join('""')


def to_dot(net: Net, marking=None, highlight_places=(), highlight_transitions=()) -> str:
    """The net as a DOT digraph.

    Parameters
    ----------
    marking : sequence of int, optional
        Tokens to draw (default: the initial marking).
    highlight_places, highlight_transitions : iterable of str
        Nodes drawn in red (e.g. a counterexample's path).
    """
    m = net.initial_marking if marking is None else tuple(marking)
    hp, ht = set(highlight_places), set(highlight_transitions)
    lines = [f"digraph {_q(net.name)} {{", "  rankdir=LR;", '  node [fontname="Helvetica"];']
    for p, k in zip(net.places, m):
        label = _lines(p.name) if not k else _lines(p.name, "●" if k == 1 else k)
        attrs = [f"label={label}", "shape=circle"]
        if p.description:
            attrs.append(f"tooltip={_q(p.description)}")
        if p.name in hp:
            attrs.append('color="#c0392b" penwidth=2.5')
        lines.append(f"  {_q('p:' + p.name)} [{', '.join(attrs)}];")
    for t in net.transitions:
        label = (_lines(t.name) if t.label is None or t.label == t.name
                 else _lines(t.name, f"[{t.label}]"))
        attrs = [f"label={label}", "shape=box", "height=0.3"]
        if t.name in ht:
            attrs.append('color="#c0392b" penwidth=2.5 style=filled fillcolor="#fadbd8"')
        lines.append(f"  {_q('t:' + t.name)} [{', '.join(attrs)}];")
        for p, w in t.inputs:
            lab = f" [label={_q(w)}]" if w != 1 else ""
            lines.append(f"  {_q('p:' + p)} -> {_q('t:' + t.name)}{lab};")
        for p, w in t.outputs:
            lab = f" [label={_q(w)}]" if w != 1 else ""
            lines.append(f"  {_q('t:' + t.name)} -> {_q('p:' + p)}{lab};")
        for p, w in t.inhibitors:
            lab = f", label={_q(w)}" if w != 1 else ""
            lines.append(f"  {_q('p:' + p)} -> {_q('t:' + t.name)} [arrowhead=odot{lab}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
