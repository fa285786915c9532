"""Hypothesis strategies for nets (needs the ``test`` extra: hypothesis).

``nets()`` draws small random nets with weights, capacities, inhibitor arcs,
labels and descriptions, for round-trip and differential tests.
"""

from __future__ import annotations

from hypothesis import strategies as st

from .net import Net, Place, Timeout, Transition

__all__ = ["nets", "names"]

_ALPHA = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
names = st.text(_ALPHA, min_size=1, max_size=1).flatmap(
    lambda c: st.text(_ALPHA + "0123456789_-", max_size=8).map(lambda s: c + s)
)
_text = st.text(
    st.characters(blacklist_categories=("Cs", "Cc"), blacklist_characters="\r\x85\u2028\u2029"),
    max_size=30,
).map(str.strip)


@st.composite
def nets(draw, max_places=6, max_transitions=6, max_weight=3, max_tokens=3,
         capacities=True, inhibitors=True, extras=True):
    """A random valid :class:`~petri.Net`."""
    pnames = draw(st.lists(names, min_size=1, max_size=max_places, unique=True))
    tnames = draw(st.lists(names.filter(lambda n: n not in pnames), max_size=max_transitions, unique=True))
    places = []
    initial = {}
    for p in pnames:
        cap = draw(st.none() | st.integers(1, max_tokens + 2)) if capacities else None
        hi = max_tokens if cap is None else min(cap, max_tokens)
        k = draw(st.integers(0, hi))
        if k:
            initial[p] = k
        timeout = None
        if extras and draw(st.booleans()) and draw(st.booleans()):
            timeout = Timeout(draw(st.floats(0.1, 100, allow_nan=False)), draw(names))
        places.append(Place(
            p, capacity=cap,
            description=draw(_text) if extras else "",
            action=draw(st.none() | names) if extras else None,
            timeout=timeout,
        ))
    weights = st.integers(1, max_weight)
    arcs = st.dictionaries(st.sampled_from(pnames), weights, max_size=3)
    transitions = []
    for t in tnames:
        transitions.append(Transition(
            t,
            label=draw(st.none() | names) if extras else None,
            inputs=draw(arcs), outputs=draw(arcs),
            inhibitors=draw(arcs) if inhibitors and draw(st.booleans()) else {},
            description=draw(_text) if extras else "",
        ))
    return Net(draw(names), places, transitions, initial,
               description=draw(_text) if extras else "")
