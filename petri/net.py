"""The :class:`Net`: an immutable place/transition net with labels.

A net has places (optional capacity), transitions (optional signal label),
weighted input and output arcs, inhibitor arcs and an initial marking.  Order
is stable: places and transitions keep the order in which they were declared,
and every vector or matrix uses that order.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net(
...     "toggle",
...     places=[Place("off"), Place("on")],
...     transitions=[
...         Transition("switch_on", inputs={"off": 1}, outputs={"on": 1}),
...         Transition("switch_off", inputs={"on": 1}, outputs={"off": 1}),
...     ],
...     initial={"off": 1},
... )
>>> net.initial_marking
(1, 0)
>>> net.incidence.tolist()
[[-1, 1], [1, -1]]
"""

from __future__ import annotations

from functools import cached_property
from types import MappingProxyType
from collections.abc import Iterable, Mapping, Sequence  # not typing: a tenth of the import time

from . import limits as L
from .errors import NetFileError, NetValidationError

__all__ = ["Place", "Transition", "Timeout", "Net", "Marking"]

Marking = tuple  # a tuple of non-negative ints, one per place, in the net's place order


def _freeze_arcs(arcs) -> tuple[tuple[str, int], ...]:
    if arcs is None:
        return ()
    if isinstance(arcs, Mapping):
        items = list(arcs.items())
    else:
        items = [(a, 1) if isinstance(a, str) else tuple(a) for a in arcs]
    return tuple(items)


class _Record:
    """An immutable record of named fields, compared and hashed by value, with the ``repr``
    of a frozen dataclass.  Written out rather than made by :mod:`dataclasses`, whose import
    and generated code took a tenth of a small ``robobk check``."""

    __slots__ = ()
    _fields: tuple = ()

    def _values(self):
        d = self.__dict__
        return tuple(d[f] for f in self._fields)

    def __setattr__(self, name, value):
        raise AttributeError(f"cannot assign to field {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"cannot delete field {name!r}")

    def __eq__(self, other):
        if other.__class__ is self.__class__:
            return self._values() == other._values()
        return NotImplemented

    def __hash__(self):
        return hash(self._values())

    def __repr__(self):
        d = self.__dict__
        return f"{type(self).__qualname__}({', '.join(f'{f}={d[f]!r}' for f in self._fields)})"


class Timeout(_Record):
    """A timer bound to a place: after ``seconds`` in the place, emit ``signal``."""

    _fields = ("seconds", "signal")

    def __init__(self, seconds: float, signal: str):
        d = self.__dict__
        d["seconds"], d["signal"] = seconds, signal


class Place(_Record):
    """A place.

    Parameters
    ----------
    name : str
        Unique among places.
    capacity : int or None
        Maximum number of tokens, or ``None`` for unlimited.
    description : str
        Free text for reports.
    action : str or None
        Name of the external action an interpreter runs while the place is
        marked (an interpreted net's place output).  The library only carries it.
    timeout : Timeout or None
        Optional timer an interpreter arms while the place is marked.
    """

    _fields = ("name", "capacity", "description", "action", "timeout")

    def __init__(self, name: str, capacity: int | None = None, description: str = "",
                 action: str | None = None, timeout: Timeout | None = None):
        d = self.__dict__
        d["name"], d["capacity"], d["description"] = name, capacity, description
        d["action"], d["timeout"] = action, timeout


class Transition(_Record):
    """A transition with its arcs.

    Parameters
    ----------
    name : str
        Unique among transitions.
    label : str or None
        The signal (event) that fires it; several transitions may share a label.
    inputs, outputs : mapping or iterable
        Arc weights by place name (``{"p": 2}``), or a list of place names
        (weight 1 each).
    inhibitors : mapping or iterable
        Inhibitor arcs: the transition is enabled only while the place holds
        fewer tokens than the arc's weight (weight 1: the place must be empty).
    description : str
        Free text for reports.
    """

    _fields = ("name", "label", "inputs", "outputs", "inhibitors", "description")

    def __init__(self, name: str, label: str | None = None, inputs=(), outputs=(), inhibitors=(),
                 description: str = ""):
        # inputs, outputs, inhibitors: a mapping or an iterable of arcs; a tuple of
        # (place, weight) once made
        d = self.__dict__
        d["name"], d["label"] = name, label
        d["inputs"], d["outputs"] = _freeze_arcs(inputs), _freeze_arcs(outputs)
        d["inhibitors"], d["description"] = _freeze_arcs(inhibitors), description

    @property
    def signal(self) -> str:
        """The label, or the name when the transition has no label."""
        return self.label if self.label is not None else self.name


class Net:
    """An immutable P/T net with capacities, inhibitor arcs and labels.

    Construction validates the net and raises
    :class:`~petri.errors.NetValidationError` naming the first problem.

    Matrices are ``|P| × |T|`` integer arrays: ``pre[p, t]`` is the weight of
    the arc from place ``p`` to transition ``t``, ``post[p, t]`` from ``t`` to
    ``p``, ``incidence = post - pre``, ``inhibit[p, t]`` the inhibitor weight
    (0 for none).
    """

    def __init__(self, name: str, places: Iterable[Place], transitions: Iterable[Transition],
                 initial: Mapping[str, int] | None = None, description: str = "",
                 source: str | None = None):
        d = self.__dict__  # immutable: the fields are set here once (and cached properties)
        d["name"], d["places"], d["transitions"] = name, tuple(places), tuple(transitions)
        init = dict(initial or {})
        d["initial"] = MappingProxyType({k: int(v) for k, v in init.items() if v})
        d["description"], d["source"] = description, source
        _validate(self, init)

    def __setattr__(self, name, value):
        raise AttributeError(f"cannot assign to field {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"cannot delete field {name!r}")

    # ------------------------------------------------------------------ identity
    def __eq__(self, other):
        if not isinstance(other, Net):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def _key(self):
        return (
            self.name,
            self.description,
            self.places,
            tuple(
                (t.name, t.label, tuple(sorted(t.inputs)), tuple(sorted(t.outputs)),
                 tuple(sorted(t.inhibitors)), t.description)
                for t in self.transitions
            ),
            tuple(sorted(self.initial.items())),
        )

    def __repr__(self):
        return f"<Net {self.name!r}: {len(self.places)} places, {len(self.transitions)} transitions>"

    # ------------------------------------------------------------------ lookups
    @cached_property
    def place_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.places)

    @cached_property
    def transition_names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.transitions)

    @cached_property
    def place_index(self) -> Mapping[str, int]:
        return MappingProxyType({n: i for i, n in enumerate(self.place_names)})

    @cached_property
    def transition_index(self) -> Mapping[str, int]:
        return MappingProxyType({n: i for i, n in enumerate(self.transition_names)})

    def place(self, name: str) -> Place:
        return self.places[self.place_index[name]]

    def transition(self, name: str) -> Transition:
        return self.transitions[self.transition_index[name]]

    @cached_property
    def labels(self) -> tuple[str, ...]:
        """Distinct signal labels in order of first appearance."""
        seen = {}
        for t in self.transitions:
            if t.label is not None:
                seen.setdefault(t.label, None)
        return tuple(seen)

    def transitions_labelled(self, label: str) -> tuple[Transition, ...]:
        """All transitions carrying ``label``, in declaration order."""
        return tuple(t for t in self.transitions if t.label == label)

    @cached_property
    def rule(self):
        """The firing rule compiled for this net (:class:`petri.firing.Rule`)."""
        from .firing import Rule

        return Rule(self)

    # ------------------------------------------------------------------ markings
    @cached_property
    def initial_marking(self) -> Marking:
        return tuple(self.initial.get(n, 0) for n in self.place_names)

    @cached_property
    def capacities(self) -> np.ndarray:
        """Capacity per place, ``-1`` for unlimited."""
        import numpy as np

        return np.array([-1 if p.capacity is None else p.capacity for p in self.places], dtype=np.int64)

    def marking(self, m: Mapping[str, int] | Sequence[int]) -> Marking:
        """Normalise a marking given as a mapping or a sequence to a tuple."""
        if isinstance(m, Mapping):
            unknown = [k for k in m if k not in self.place_index]
            if unknown:
                raise KeyError(f"unknown place(s) {', '.join(map(str, unknown))} in marking")
            return tuple(int(m.get(n, 0)) for n in self.place_names)
        out = tuple(int(x) for x in m)
        if len(out) != len(self.places):
            raise ValueError(f"marking has {len(out)} entries, the net has {len(self.places)} places")
        return out

    def marking_dict(self, m: Sequence[int], *, nonzero: bool = True) -> dict[str, int]:
        """A marking as ``{place: tokens}`` (only marked places by default)."""
        return {n: int(k) for n, k in zip(self.place_names, m) if k or not nonzero}

    def format_marking(self, m: Sequence[int]) -> str:
        """``"X0"`` or ``"p1 + 2·p3"``; ``"∅"`` for the empty marking."""
        parts = [n if k == 1 else f"{k}·{n}" for n, k in zip(self.place_names, m) if k]
        return " + ".join(parts) if parts else "∅"

    # ------------------------------------------------------------------ matrices
    # numpy is imported on first use: loading a net and the plain search of small
    # nets (petri.quick) need no arrays, and numpy takes a tenth of a second to import.
    def _matrix(self, attr: str) -> np.ndarray:
        import numpy as np

        a = np.zeros((len(self.places), len(self.transitions)), dtype=np.int64)
        for j, t in enumerate(self.transitions):
            for p, w in getattr(t, attr):
                a[self.place_index[p], j] += w
        a.setflags(write=False)
        return a

    @cached_property
    def pre(self) -> np.ndarray:
        return self._matrix("inputs")

    @cached_property
    def post(self) -> np.ndarray:
        return self._matrix("outputs")

    @cached_property
    def inhibit(self) -> np.ndarray:
        return self._matrix("inhibitors")

    @cached_property
    def incidence(self) -> np.ndarray:
        c = self.post - self.pre
        c.setflags(write=False)
        return c

    @property
    def has_inhibitors(self) -> bool:
        return any(t.inhibitors for t in self.transitions)

    @property
    def has_capacities(self) -> bool:
        return any(p.capacity is not None for p in self.places)

    @property
    def is_ordinary(self) -> bool:
        """All arc weights are 1 (no inhibitors)."""
        return (all(w <= 1 for t in self.transitions for _, w in t.inputs + t.outputs)
                and not self.has_inhibitors)

    # ------------------------------------------------------------------ edits
    def replace(self, **changes) -> "Net":
        """A copy with some fields replaced (the net itself stays immutable)."""
        fields = dict(name=self.name, places=self.places, transitions=self.transitions,
                      initial=dict(self.initial), description=self.description, source=self.source)
        fields.update(changes)
        return Net(**fields)


def _validate(net: Net, init: dict) -> None:
    src = net.source

    def fail(where, expected, found):
        raise NetValidationError(src, where, expected, found)

    if not net.places:
        fail(None, "at least one place", "a net with no places")
    P, T = len(net.places), len(net.transitions)
    if P > L.MAX_PLACES or T > L.MAX_TRANSITIONS or P * T > L.MAX_DENSE_CELLS:
        fail(None, f"a net of at most {L.MAX_PLACES} places, {L.MAX_TRANSITIONS} transitions and "
             f"{L.MAX_DENSE_CELLS} place×transition pairs", f"{P} places and {T} transitions")

    def name_ok(name, where, what):
        try:
            L.check_name(name, src, where, what)
        except NetFileError as exc:
            fail(exc.where, exc.expected, exc.found)

    if not isinstance(net.name, str):
        fail(None, "a net name (string)", repr(net.name)[:40])
    name_ok(net.name, "the net's name", "a net name")
    seen = set()
    for p in net.places:
        if not isinstance(p.name, str) or not p.name:
            fail(None, "a non-empty place name", repr(p.name))
        name_ok(p.name, f"place {L.excerpt(p.name)}", "a place name")
        if p.timeout is not None:
            s = p.timeout.seconds
            if isinstance(s, bool) or not isinstance(s, (int, float)) or not (0 < s < float("inf")):
                fail(f"place {p.name!r}", "a timeout of a positive, finite number of seconds", repr(s))
        if p.name in seen:
            fail(f"place {p.name!r}", "unique place names", f"place {p.name!r} declared twice")
        seen.add(p.name)
        if p.capacity is not None and (isinstance(p.capacity, bool) or not isinstance(p.capacity, int) or not 1 <= p.capacity <= L.MAX_TOKENS):
            fail(f"place {p.name!r}", "a capacity that is a positive integer", repr(p.capacity))
    tseen = set()
    for t in net.transitions:
        if not isinstance(t.name, str) or not t.name:
            fail(None, "a non-empty transition name", repr(t.name))
        name_ok(t.name, f"transition {L.excerpt(t.name)}", "a transition name")
        if t.label is not None:
            if not isinstance(t.label, str) or not t.label:
                fail(f"transition {t.name!r}", "a non-empty signal label", repr(t.label)[:40])
            name_ok(t.label, f"transition {L.excerpt(t.name)}", "a signal label")
        if t.name in tseen:
            fail(f"transition {t.name!r}", "unique transition names",
                 f"transition {t.name!r} declared twice")
        if t.name in seen:
            fail(f"transition {t.name!r}", "transition names distinct from place names",
                 f"{t.name!r} names both a place and a transition")
        tseen.add(t.name)
        for kind in ("inputs", "outputs", "inhibitors"):
            arc_places = set()
            for p, w in getattr(t, kind):
                if p not in seen:
                    fail(f"transition {t.name!r}", f"{kind} naming declared places",
                         f"unknown place {p!r}")
                if p in arc_places:
                    fail(f"transition {t.name!r}", f"each place once in {kind}",
                         f"place {p!r} repeated")
                arc_places.add(p)
                if isinstance(w, bool) or not isinstance(w, int) or not 1 <= w <= L.MAX_TOKENS:
                    fail(f"transition {t.name!r}", "arc weights that are positive integers",
                         f"weight {w!r} on the arc with {p!r}")
    for p, k in init.items():
        if p not in seen:
            fail("initial marking", "declared places", f"unknown place {p!r}")
        if isinstance(k, bool) or not isinstance(k, int):
            fail(f"initial marking of {p!r}", "a non-negative integer", repr(k))
        if not 0 <= k <= L.MAX_TOKENS:
            fail(f"initial marking of {p!r}", f"a non-negative number of tokens, at most {L.MAX_TOKENS}", str(k))
        cap = net.place(p).capacity if p in seen else None
        if cap is not None and k > cap:
            fail(f"initial marking of {p!r}", f"at most its capacity {cap}", f"{k} tokens")
