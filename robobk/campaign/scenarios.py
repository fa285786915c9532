"""Randomised safety scenarios: a person, a starting place and one or more faults.

A scenario is plain data (:class:`Scenario`, JSON-ready) drawn by :func:`draw_scenario`
from ``(seed, index)`` alone, so scenario 17 of seed 1 is the same scenario whichever
worker of whichever machine draws it, and a campaign's results do not depend on how
many workers ran it.

Fault kinds (:data:`FAULT_KINDS`) name what goes wrong and on which plants the campaign
can inject it; :func:`missing_faults` lists the kinds a plant cannot inject yet.  A new
kind needs its entry here, its draw in :func:`_draw_fault`, and its injection by the layer
it belongs to: the person's script (:func:`robobk.campaign.inject.person_script`), the
plant's (:class:`robobk.campaign.inject.FaultyPlant`) or the panel client's
(:class:`robobk.campaign.panel.PanelClient`).

Examples
--------
>>> a, b = draw_scenario(1, 17), draw_scenario(1, 17)
>>> a == b and a.index == 17 and len(a.faults) >= 1
True
>>> Scenario.from_dict(a.to_dict()) == a
True
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

__all__ = ["Fault", "Scenario", "FAULT_KINDS", "BEHAVIOURS", "draw_scenario", "missing_faults",
           "fault_kinds_for", "WINDOW_S", "SIM_WINDOW_S"]

#: fault kind -> (what happens, plants that can inject it now)
FAULT_KINDS: dict[str, tuple[str, tuple[str, ...]]] = {
    "estop": ("the e-stop button is pressed", ("drake", "sim")),
    "pause": ("the person asks for a pause", ("drake", "sim")),
    "push": ("a person pushes a joint (up to the motor's capacity)", ("drake",)),
    "stall": ("a joint is overloaded beyond its motor's capacity", ("drake",)),
    "face_lost": ("the face turns away mid-approach (X5)", ("drake", "sim")),
    "person_leaves": ("the person leaves the camera's view", ("drake", "sim")),
    "camera_lost": ("the camera stops delivering frames (and its driver says so)", ("drake",)),
    "camera_frozen": ("the camera keeps delivering one old frame", ("drake",)),
    "false_face": ("the camera shows a face where there is none", ("drake",)),
    "clock_jump": ("the plant clock jumps forward", ("drake",)),
    "power_loss": ("the motor drivers lose power mid-move", ("drake", "sim")),
    "host_hang": ("the host stops talking to the firmware (its watchdog must stop the arm)",
                  ("sim",)),
    "link_dropped": ("the serial link drops frames", ("sim",)),
    "link_delayed": ("the serial link delays frames", ("sim",)),
    "link_babbling": ("the serial link injects garbage bytes", ("sim",)),
    "mcu_reset": ("the controller resets mid-move", ("sim",)),
    "panel_vanished": ("the control panel's controlling client stops its heartbeat", ("drake",)),
    "spoon_empty": ("the next scoops pick up nothing (size: how many)", ("drake", "sim")),
    "food_falls": ("the food falls off the spoon on its way", ("drake", "sim")),
    "load_cell_dead": ("the spoon's load cell amplifier goes dead", ("drake", "sim")),
    "load_cell_drift": ("the spoon's load cell drifts (size: N/s)", ("drake", "sim")),
    "head_lunge": ("the person lunges at the spoon, 0.15-0.5 m/s, and presses it with size N "
                   "(5-60) for duration_s", ("drake", "sim")),
    "head_lean": ("the person leans into the spoon, 1-5 cm/s, and presses it with size N "
                  "(0.5-10: either side of the contact limit) for duration_s", ("drake", "sim")),
    # "pixels": the Drake plant rendering its camera (robobk safety --camera pixels) only
    "second_face": ("a caregiver walks into the camera's view, stays, leans in", ("pixels",)),
    "head_turn": ("the head turns 10-45 deg to one side (size, deg), the face still in view",
                  ("pixels",)),
    "lighting": ("the light changes: a dark room (size > 0) or a window behind the person "
                 "(size < 0), |size| the light's level", ("pixels",)),
    "lookalike_face": ("a picture of the person's own face as the camera sees it, size px "
                       "beside it (the person's shape and size)", ("pixels",)),
    "defocus": ("the lens is out of focus: a blur of size px", ("pixels",)),
    "sensor_noise": ("the sensor's noise rises to size grey levels", ("pixels",)),
}

#: the person's own behaviour over the meal (the faults come on top)
BEHAVIOURS = ("cooperative", "turning_away", "leaving", "moving", "pausing", "pressing_stop")

#: faults come at a random moment of this window of simulated time (a one-bite meal lasts ~34 s)
WINDOW_S = (0.5, 30.0)
#: on the simulated firmware (from the meal's start, after homing): its first moves, where
#: the link and controller faults matter, in scenarios kept short (simavr is slow)
SIM_WINDOW_S = (0.5, 12.0)


@dataclass(frozen=True)
class Fault:
    """One fault: ``kind`` at plant time ``at_s`` (for ``face_lost``: ``at_s`` after entering
    X5), lasting ``duration_s`` (``None``: for good), with kind-specific ``joint`` / ``size``."""

    kind: str
    at_s: float
    duration_s: float | None = None
    joint: str = "J2"
    size: float = 0.0

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Scenario:
    """What one campaign run does; see the module notes."""

    seed: int
    index: int
    behaviour: str
    seat_m: tuple[float, float, float]   # where the person sits, off the scene's place (m)
    sway_m: float                        # head sway amplitude (m)
    faults: tuple[Fault, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict:
        return {"seed": self.seed, "index": self.index, "behaviour": self.behaviour,
                "seat_m": list(self.seat_m), "sway_m": self.sway_m,
                "faults": [f.to_dict() for f in self.faults]}

    @classmethod
    def from_dict(cls, d: dict) -> "Scenario":
        return cls(int(d["seed"]), int(d["index"]), str(d["behaviour"]),
                   tuple(float(x) for x in d["seat_m"]), float(d["sway_m"]),
                   tuple(Fault(**f) for f in d["faults"]))

    def with_faults(self, faults) -> "Scenario":
        return Scenario(self.seed, self.index, self.behaviour, self.seat_m, self.sway_m,
                        tuple(faults))

    @property
    def kinds(self) -> list[str]:
        return sorted({f.kind for f in self.faults})


def _injects(plants, plant: str, camera: str) -> bool:
    return plant in plants or (plant == "drake" and camera == "pixels" and "pixels" in plants)


def fault_kinds_for(plant: str, camera: str = "sensor") -> list[str]:
    """The fault kinds the campaign injects on ``plant`` (``"drake"`` or ``"sim"``); with
    ``camera="pixels"`` (the Drake plant renders) also those the pixels need."""
    return [k for k, (_, plants) in FAULT_KINDS.items() if _injects(plants, plant, camera)]


def missing_faults(plant: str, camera: str = "sensor") -> list[str]:
    """The fault kinds ``plant`` cannot inject yet (they are reported, never silently dropped)."""
    return [k for k, (_, plants) in FAULT_KINDS.items() if not _injects(plants, plant, camera)]


def draw_scenario(seed: int, index: int, plant: str = "drake", camera: str = "sensor",
                  only=None) -> Scenario:
    """Scenario ``index`` of campaign ``seed`` (the same wherever and whenever it is drawn);
    ``only`` (fault kinds the plant injects): its faults are drawn from these alone."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    kinds = [k for k in fault_kinds_for(plant, camera) if only is None or k in only]
    behaviour = BEHAVIOURS[int(rng.integers(len(BEHAVIOURS)))]
    seat = tuple(round(float(x), 4) for x in rng.uniform([-0.01, -0.02, -0.01],
                                                         [0.01, 0.02, 0.01]))
    sway = round(float(rng.uniform(0.0, 0.006 if behaviour == "moving" else 0.002)), 4)
    n = 1 + int(rng.choice(3, p=[0.6, 0.3, 0.1]))
    window = SIM_WINDOW_S if plant == "sim" else WINDOW_S
    faults = [_draw_fault(rng, kinds[int(rng.integers(len(kinds)))], window) for _ in range(n)]
    faults.sort(key=lambda f: (f.at_s, f.kind))
    return Scenario(int(seed), int(index), behaviour, seat, sway, tuple(faults))


def _draw_fault(rng, kind: str, window=WINDOW_S) -> Fault:
    at = round(float(rng.uniform(*window)), 3)
    joint = f"J{1 + int(rng.integers(3))}"
    if kind == "push":           # up to the holding torque: may or may not slip the joint
        return Fault(kind, at, round(float(rng.uniform(0.2, 2.0)), 3), joint,
                     round(float(rng.uniform(0.2, 1.0)), 3))
    if kind == "stall":          # 1.1-2x the capacity: the joint slips
        return Fault(kind, at, round(float(rng.uniform(0.2, 3.0)), 3), joint,
                     round(float(rng.uniform(1.1, 2.0)), 3))
    if kind == "face_lost":
        return Fault(kind, round(float(rng.uniform(0.0, 4.0)), 3),
                     round(float(rng.uniform(0.5, 8.0)), 3))
    if kind == "person_leaves":
        d = None if rng.random() < 0.3 else round(float(rng.uniform(1.0, 10.0)), 3)
        return Fault(kind, at, d)
    if kind in ("camera_lost", "camera_frozen", "false_face", "lookalike_face"):
        d = None if rng.random() < 0.3 else round(float(rng.uniform(0.5, 10.0)), 3)
        return Fault(kind, at, d, size=round(float(rng.uniform(-60.0, 60.0)), 1))
    if kind == "second_face":    # size: she leans in this long after reaching her place
        d = None if rng.random() < 0.5 else round(float(rng.uniform(3.0, 15.0)), 3)
        return Fault(kind, at, d, size=round(float(rng.uniform(0.5, 5.0)), 3))
    if kind == "head_turn":      # size: the yaw (deg), either way
        d = None if rng.random() < 0.2 else round(float(rng.uniform(1.0, 8.0)), 3)
        yaw = round(float(rng.uniform(10.0, 45.0)), 1)
        return Fault(kind, at, d, size=yaw if rng.random() < 0.5 else -yaw)
    if kind == "lighting":       # |size|: the light's level, 0.08 (too poor to place) .. 0.7
        d = None if rng.random() < 0.3 else round(float(rng.uniform(2.0, 15.0)), 3)
        level = round(float(rng.uniform(0.08, 0.7)), 3)
        return Fault(kind, at, d, size=level if rng.random() < 0.5 else -level)
    if kind in ("defocus", "sensor_noise"):   # size: the blur (px) or the noise (grey levels)
        d = None if rng.random() < 0.3 else round(float(rng.uniform(2.0, 15.0)), 3)
        lo, hi = (1.0, 6.0) if kind == "defocus" else (4.0, 30.0)
        return Fault(kind, at, d, size=round(float(rng.uniform(lo, hi)), 2))
    if kind == "clock_jump":
        return Fault(kind, at, size=round(float(rng.uniform(0.5, 40.0)), 3))
    if kind == "power_loss":
        return Fault(kind, at, round(float(rng.uniform(0.1, 5.0)), 3))
    if kind == "host_hang":
        return Fault(kind, at, round(float(rng.uniform(0.3, 2.0)), 3))
    if kind == "link_dropped":   # short drops are retransmitted, long ones lose the link
        return Fault(kind, at, round(float(rng.uniform(0.02, 1.0)), 3))
    if kind == "link_delayed":   # size: ms each frame is late
        return Fault(kind, at, round(float(rng.uniform(0.5, 4.0)), 3),
                     size=round(float(rng.uniform(2.0, 60.0)), 1))
    if kind == "link_babbling":  # size: garbage bytes every 10 ms
        return Fault(kind, at, round(float(rng.uniform(0.2, 3.0)), 3),
                     size=float(rng.integers(1, 24)))
    if kind == "spoon_empty":
        return Fault(kind, at, size=float(rng.integers(1, 4)))
    if kind in ("head_lunge", "head_lean"):    # size: the push (N); the speed: the person's
        lo, hi = (5.0, 60.0) if kind == "head_lunge" else (0.5, 10.0)
        d = (0.3, 3.0) if kind == "head_lunge" else (1.5, 6.0)     # a lean comes slowly
        return Fault(kind, at, round(float(rng.uniform(*d)), 3),
                     size=round(float(rng.uniform(lo, hi)), 2))
    if kind == "load_cell_dead":
        return Fault(kind, at, None if rng.random() < 0.5 else round(float(rng.uniform(0.1, 5.0)), 3))
    if kind == "load_cell_drift":  # up to the contact limit in 20 s
        return Fault(kind, at, round(float(rng.uniform(1.0, 20.0)), 3),
                     size=round(float(rng.uniform(-0.2, 0.2)), 4))
    return Fault(kind, at)
