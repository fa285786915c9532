"""Promela export of a P/T net, for an independent check with SPIN.

One process, one ``do`` loop, one ``atomic`` guarded step per transition
(interleaving semantics).  A marking in which no transition is enabled blocks
the loop, which SPIN reports as an invalid end state: that is the deadlock
verdict.

Examples
--------
>>> from petri.examples import toggle_net
>>> print(to_promela(toggle_net()).splitlines()[-3])
  :: atomic { (p1 >= 1) -> p0 = p0 + 1; p1 = p1 - 1 }  /* finish */
"""

from __future__ import annotations

from .net import Net

__all__ = ["to_promela"]


def to_promela(net: Net, bounds=None) -> str:
    """The net as a Promela model (places become globals ``p0 … pn``).

    Parameters
    ----------
    bounds : list of int, optional
        Known place bounds; places bounded by 255 become ``byte``, others ``int``.
    """
    if bounds is None:
        from .structural import structural_bounds

        bounds = structural_bounds(net)
    names = net.place_names
    v = {n: f"p{i}" for i, n in enumerate(names)}
    m0 = net.initial_marking
    lines = [f"/* net {net.name}: {len(names)} places, {len(net.transitions)} transitions */"]
    for i, n in enumerate(names):
        typ = "byte" if bounds[i] is not None and bounds[i] <= 255 else "int"
        lines.append(f"{typ} {v[n]} = {m0[i]};  /* {n} */")
    lines.append("")
    lines.append("active proctype net() {")
    lines.append("  do")
    for t in net.transitions:
        guard = [f"({v[p]} >= {w})" for p, w in t.inputs]
        guard += [f"({v[p]} < {w})" for p, w in t.inhibitors]
        pre, post = dict(t.inputs), dict(t.outputs)
        for p, w in t.outputs:
            cap = net.place(p).capacity
            grow = w - pre.get(p, 0)
            if cap is not None and grow > 0:
                guard.append(f"({v[p]} + {grow} <= {cap})")
        eff = []
        for p in names:
            d = post.get(p, 0) - pre.get(p, 0)
            if d < 0:
                eff.append(f"{v[p]} = {v[p]} - {-d}")
            elif d > 0:
                eff.append(f"{v[p]} = {v[p]} + {d}")
        body = "; ".join(eff) if eff else "skip"
        lines.append(f"  :: atomic {{ {' && '.join(guard) or '1'} -> {body} }}  /* {t.name} */")
    lines.append("  od")
    lines.append("}")
    return "\n".join(lines) + "\n"
