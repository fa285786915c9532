"""One exception hierarchy for the Petri-net library.

Every message says what was expected and what was found, so that a user can
mend a file without reading the code.
"""

from __future__ import annotations

__all__ = [
    "PetriError",
    "NetFileError",
    "NetValidationError",
    "NotEnabled",
    "StateSpaceLimit",
    "Unbounded",
]


class PetriError(Exception):
    """Base class of every error raised by :mod:`petri`."""


class NetFileError(PetriError):
    """A net file (or a data file read with the same loaders) is malformed.

    Parameters
    ----------
    file : str or None
        Path of the file, or ``None`` for data given in memory.
    where : str or None
        ``"line 12"`` for YAML, ``"element 'p3'"`` for PNML, or a key path.
    expected, found : str
        What the loader expected and what it found instead.
    """

    def __init__(self, file, where, expected, found, hint=None):
        self.file = None if file is None else str(file)
        self.where = where
        self.expected = expected
        self.found = found
        self.hint = hint
        super().__init__(self._message())

    def _message(self) -> str:
        loc = self.file or "<data>"
        if self.where:
            loc = f"{loc}, {self.where}"
        msg = f"{loc}: expected {self.expected}, found {self.found}"
        if self.hint:
            msg += f". {self.hint}"
        return msg


class NetValidationError(NetFileError):
    """A net is structurally invalid (unknown place, duplicate name, bad weight...)."""


class NotEnabled(PetriError):
    """A transition was fired in a marking that does not enable it.

    Attributes
    ----------
    transition : str
        Name of the transition.
    reasons : list of str
        One sentence per blocking condition (missing tokens, capacity,
        inhibitor).
    """

    def __init__(self, transition: str, reasons: list[str]):
        self.transition = transition
        self.reasons = list(reasons)
        super().__init__(
            f"transition {transition!r} is not enabled: " + "; ".join(self.reasons)
        )


class StateSpaceLimit(PetriError):
    """The state-space exploration reached its configured limit of states."""

    def __init__(self, limit: int, explored: int | None = None):
        self.limit = limit
        self.explored = explored
        super().__init__(
            f"state space exceeds the limit of {limit} states"
            + (f" ({explored} explored)" if explored is not None else "")
            + "; raise --max-states or check the net for an unbounded place"
        )


class Unbounded(PetriError):
    """The net is unbounded where a bounded net was required.

    Attributes
    ----------
    places : list of str
        The places that can hold arbitrarily many tokens.
    trace : list of str
        A firing sequence that pumps tokens into them, where known.
    """

    def __init__(self, places, trace=None):
        self.places = list(places)
        self.trace = list(trace or [])
        super().__init__(
            "net is unbounded: places " + ", ".join(self.places) + " can grow without limit"
        )
