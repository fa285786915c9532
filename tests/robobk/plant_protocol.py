"""What ``isinstance(x, Plant)`` does not check: a runtime-checkable Protocol only looks for
the members' names.  :func:`protocol_mismatches` also holds each method to the protocol's
parameters (names, kinds, keyword-only ``tag``) and the properties to being properties."""

from __future__ import annotations

import inspect

from robobk.plants import Plant

#: the protocol's members, from its own definition
MEMBERS = sorted(n for n in vars(Plant) if not n.startswith("_")) + ["n_joints"]


def protocol_mismatches(plant) -> list[str]:
    """What ``plant`` (an instance) lacks or defines differently from :class:`Plant`."""
    out = []
    cls = type(plant)
    for name in MEMBERS:
        if name == "n_joints":
            if getattr(plant, "n_joints", None) != 4:
                out.append(f"n_joints is {getattr(plant, 'n_joints', None)!r}, expected 4")
            continue
        proto = inspect.getattr_static(Plant, name)
        try:
            mine = inspect.getattr_static(cls, name)
        except AttributeError:
            out.append(f"{name} is missing")
            continue
        if isinstance(proto, property):
            if not isinstance(mine, property):
                out.append(f"{name} is not a property")
            continue
        if not callable(mine):
            out.append(f"{name} is not a method")
            continue
        want = [(p.name, p.kind) for p in inspect.signature(proto).parameters.values()]
        have = [(p.name, p.kind) for p in inspect.signature(mine).parameters.values()
                if p.kind not in (p.VAR_KEYWORD,)]
        if have[:len(want)] != want or any(p.default is p.empty for p in
                                           list(inspect.signature(mine).parameters.values())[len(want):]
                                           if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)):
            out.append(f"{name}{inspect.signature(mine)}: expected {name}{inspect.signature(proto)}")
    return out
