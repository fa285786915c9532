"""Errors of the robot layer; each message says what was expected and what was found."""

from __future__ import annotations

from petri.errors import NetFileError, PetriError

__all__ = ["RobobkError", "DataFileError", "Unreachable", "PlantFault", "PetriError"]


class RobobkError(Exception):
    """Base class of the robot layer's errors."""


class DataFileError(NetFileError, RobobkError):
    """A robot data file (scenario, poses, camera, limits...) is malformed."""


class Unreachable(RobobkError):
    """An inverse-kinematics target cannot be reached; ``reason`` says why."""

    def __init__(self, message: str, reason: str = "out of reach"):
        self.reason = reason
        super().__init__(message)


class PlantFault(RobobkError):
    """The plant (simulated or real) reported a fault it cannot recover from."""
