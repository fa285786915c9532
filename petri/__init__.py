"""A small, exact Petri-net library: model, firing rule, formats and analyses.

The package knows nothing of robots.  A :class:`Net` is an immutable value;
analyses are free functions over it (networkx style).
"""

from .errors import NetFileError, NetValidationError, NotEnabled, PetriError, StateSpaceLimit, Unbounded
from .firing import enabled, fire, fire_sequence, is_enabled, successors, why_not_enabled
from .net import Marking, Net, Place, Timeout, Transition

__all__ = [
    "Net", "Place", "Transition", "Timeout", "Marking",
    "enabled", "is_enabled", "fire", "fire_sequence", "successors", "why_not_enabled",
    "PetriError", "NetFileError", "NetValidationError", "NotEnabled", "StateSpaceLimit", "Unbounded",
]
