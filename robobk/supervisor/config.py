"""The supervisor's configuration, as data (``models/supervisor.yaml``, key ``supervisor``).

Examples
--------
>>> cfg = SupervisorConfig()
>>> cfg.emergency_label, cfg.event_signals["stall"]
('u8', 'u8')
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated

from pydantic import Field

__all__ = ["SupervisorConfig", "TimeoutSpec", "DEFAULT_EVENT_SIGNALS", "load_config", "SUPERVISOR_FILE"]

#: Plant event name → net signal.  Faults stop the robot (u8); the user's
#: buttons pause (u10), release the e-stop (u9) and confirm/start (u1).
DEFAULT_EVENT_SIGNALS = {
    "estop_pressed": "u8",
    "stall": "u8",
    "limit": "u8",
    "collision": "u8",
    "link_lost": "u8",
    "camera_lost": "u8",
    "safety_violation": "u8",
    "fault": "u8",
    "pause_requested": "u10",
    "hold_pressed": "u10",
    "estop_released": "u9",
    "start_requested": "u1",
    "resume_pressed": "u1",
}


@dataclass(frozen=True)
class TimeoutSpec:
    """After ``seconds`` in the place, offer ``signal`` to the net."""

    seconds: Annotated[float, Field(gt=0, le=86400.0)]
    signal: str

    def __post_init__(self):
        if not 0 < self.seconds < float("inf"):
            raise ValueError(f"seconds must be more than 0, found {self.seconds}")


@dataclass(frozen=True)
class SupervisorConfig:
    """How the supervisor binds a net to a plant.

    Attributes
    ----------
    emergency_label : str
        The net's emergency signal: it pre-empts every queued event, and a
        marking that breaks an invariant is replaced by the marking its
        transitions lead to.
    event_signals : dict
        Plant event name → signal (see :data:`DEFAULT_EVENT_SIGNALS`).  Keys
        given here replace the defaults one by one; map to ``""`` to ignore.
    timeouts : dict
        Place → :class:`TimeoutSpec`, overriding the net's own place timeouts.
    bindings : dict
        Place → action name, overriding the net's ``action`` field.
    strict_bindings : bool
        An action name without an implementation is an error (else the place
        gets no action and the start record says so).
    check_invariants : bool
        Check every reached marking against the P-invariants.
    period_s : float
        Control period of :meth:`Supervisor.run` (plant time per step).
    """

    emergency_label: str = "u8"
    event_signals: dict[str, str] = field(default_factory=dict)
    timeouts: dict[str, TimeoutSpec] = field(default_factory=dict)
    bindings: dict[str, str] = field(default_factory=dict)
    strict_bindings: bool = True
    check_invariants: bool = True
    period_s: Annotated[float, Field(gt=0, le=1.0)] = 0.01

    def __post_init__(self):
        merged = dict(DEFAULT_EVENT_SIGNALS)
        merged.update(self.event_signals)
        object.__setattr__(self, "event_signals", {k: v for k, v in merged.items() if v})
        if not 0 < self.period_s <= 1.0:
            raise ValueError(f"period_s must be within 0..1 s, found {self.period_s}")


def load_config(path=None) -> SupervisorConfig:
    """The ``supervisor`` section of ``models/supervisor.yaml`` (or ``path``).

    Raises
    ------
    DataFileError
        Naming file, line, what was expected and what was found.
    """
    from ..config.schema import load_dataclass

    return load_dataclass(SupervisorConfig, path or SUPERVISOR_FILE, ("supervisor",))


from ..config.paths import SUPERVISOR_FILE  # noqa: E402  (re-exported)
