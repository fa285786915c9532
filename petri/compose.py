"""Synchronous product of nets on shared signal labels.

Transitions that carry the same label in several nets fire together: the
product has one transition for every combination of one such transition from
each net that uses the label.  Unlabelled transitions, and labels only one
net uses, stay local.  Places are the disjoint union (a place name used in two
nets is an error: rename it, or it would silently fuse two states).

Examples
--------
>>> from petri import Net, Place, Transition
>>> a = Net("a", [Place("a0"), Place("a1")],
...         [Transition("go", label="s", inputs=["a0"], outputs=["a1"])], initial={"a0": 1})
>>> b = Net("b", [Place("b0"), Place("b1")],
...         [Transition("step", label="s", inputs=["b0"], outputs=["b1"]),
...          Transition("local", inputs=["b1"], outputs=["b0"])], initial={"b0": 1})
>>> p = product(a, b)
>>> p.transition_names
('go|step', 'local')
>>> p.initial_marking
(1, 0, 1, 0)
"""

from __future__ import annotations

from itertools import product as cartesian

from .errors import NetValidationError
from .net import Net, Transition

__all__ = ["product", "with_initial"]


def product(*nets: Net, name: str | None = None) -> Net:
    """The synchronous product of ``nets`` (see the module docstring).

    Raises
    ------
    NetValidationError
        When two nets declare a place with the same name.
    """
    if not nets:
        raise ValueError("product() needs at least one net")
    owner = {}
    places = []
    for net in nets:
        for p in net.places:
            if p.name in owner:
                raise NetValidationError(net.source, f"place {p.name!r}",
                                         "place names distinct across the composed nets",
                                         f"{p.name!r} in both {owner[p.name]!r} and {net.name!r}")
            owner[p.name] = net.name
            places.append(p)
    users = {}
    for i, net in enumerate(nets):
        for t in net.transitions:
            if t.label is not None:
                users.setdefault(t.label, [])
                if i not in users[t.label]:
                    users[t.label].append(i)
    done_labels = set()
    trs = []
    for i, net in enumerate(nets):
        for t in net.transitions:
            if t.label is None or len(users[t.label]) == 1:
                trs.append(t)
                continue
            if t.label in done_labels:
                continue
            done_labels.add(t.label)
            groups = [nets[j].transitions_labelled(t.label) for j in users[t.label]]
            for combo in cartesian(*groups):
                trs.append(_merge(combo, t.label))
    initial = {}
    for net in nets:
        initial.update(net.initial)
    nm = name or "⊗".join(n.name for n in nets)
    desc = "Synchronous product of " + ", ".join(n.name for n in nets)
    return Net(nm, places, trs, initial=initial, description=desc)


def _merge(combo, label) -> Transition:
    inputs, outputs, inh = {}, {}, {}
    for t in combo:
        inputs.update(dict(t.inputs))
        outputs.update(dict(t.outputs))
        inh.update(dict(t.inhibitors))
    return Transition("|".join(t.name for t in combo), label=label, inputs=inputs,
                      outputs=outputs, inhibitors=inh,
                      description="; ".join(t.description for t in combo if t.description))


def with_initial(net: Net, changes: dict) -> Net:
    """A copy of ``net`` with some places' initial tokens replaced (``{"bowl": 10}``)."""
    init = dict(net.initial)
    for p, k in changes.items():
        if p not in net.place_index:
            raise NetValidationError(net.source, "initial marking", f"a place of net {net.name!r}",
                                     f"unknown place {p!r}")
        init[p] = int(k)
    return net.replace(initial=init)
