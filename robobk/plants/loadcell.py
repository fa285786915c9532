"""The spoon's load cell as the host sees it: food on the spoon, the bite taken, contact.

A bar load cell under the spoon mount and an HX711 amplifier (firmware/README.md) measure the
force along the cell's axis, tared with the empty spoon: positive = pressing down (the food's
weight), negative = pushing the spoon up (lips, a face).  The firmware samples it at 80 Hz,
halts by itself on a contact beyond ``CONTACT_LIMIT`` (alarm CONTACT) and reports the force
and a sample counter in every STATUS (``load_mn``, ``load_seq``).

:class:`LoadReading` is what a plant's ``load_reading()`` returns: the serial plant builds it
from STATUS, the Drake plant from :class:`SimulatedCell`, which turns the simulation's food
on the spoon and its spoon-to-head penetration into the force the cell would read (the head
as a spring of ISO/TS 15066's face stiffness), sampled at the chip's rate.  The feeding
actions decide from readings only (:mod:`robobk.feeding.load`); what the simulator knows
(``spoon_loaded``, the person's ``bite_taken``) is for scoring.

Examples
--------
>>> cell = SimulatedCell()
>>> r = cell.sample(0.02, food_kg=0.01, contact_n=0.0)
>>> round(r.grams, 1), r.healthy
(10.0, True)
>>> cell.sample(0.021, food_kg=0.0, contact_n=0.0).seq == r.seq   # the same 12.5 ms sample
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..hardware.protocol_gen import LOADCELL_HZ

__all__ = ["G", "LoadReading", "SimulatedCell", "FACE_STIFFNESS_N_PER_M", "CellOfTheSpoon"]

#: standard gravity (the cell is calibrated in newtons; grams are for people)
G = 9.80665
#: ISO/TS 15066:2016, Table A.2: the effective spring constant of the face, 75 N/mm
FACE_STIFFNESS_N_PER_M = 75_000.0


@dataclass(frozen=True)
class LoadReading:
    """One sample of the spoon's cell: ``newtons`` (tared; positive = pressing down) at plant
    time ``time``; ``seq`` counts the samples (a new one every 12.5 ms; the same ``seq`` is
    the same sample); ``healthy`` is False when the amplifier is dead (then ``newtons`` is 0
    and means nothing)."""

    time: float
    newtons: float
    seq: int
    healthy: bool = True

    @property
    def grams(self) -> float:
        """The force as the mass whose weight it is, in g."""
        return self.newtons / G * 1000.0


class SimulatedCell:
    """The cell the simulated arm carries: ``sample(t, food_kg, contact_n)`` reads the food's
    weight minus the contact force's push (``contact_n`` > 0 pushes the spoon up), as a new
    sample only when ``t`` enters a new period of the chip's 80 Hz (else the last one; its
    ``seq`` is the period's number).
    ``dead`` makes it an unplugged amplifier (campaign fault ``load_cell_dead``);
    ``drift_n_per_s`` a drifting bridge (``load_cell_drift``)."""

    def __init__(self, rate_hz: float = LOADCELL_HZ):
        self.period = 1.0 / rate_hz
        self.dead = False
        self.drift_n_per_s = 0.0
        self.drift_from_s = 0.0      # the drift's start (plant time)
        self._last = LoadReading(0.0, 0.0, 0, True)
        self._k = -1

    def sample(self, t: float, food_kg: float, contact_n: float) -> LoadReading:
        k = int(math.floor(t / self.period + 1e-9))
        if k == self._k:
            return self._last
        self._k = k
        if self.dead:
            self._last = LoadReading(t, 0.0, self._last.seq, False)
            return self._last
        f = food_kg * G - contact_n + self.drift_n_per_s * max(0.0, t - self.drift_from_s)
        # seq counts the chip's periods (a plant stepping slower than 80 Hz skips some)
        self._last = LoadReading(t, f, k, True)
        return self._last


class CellOfTheSpoon:
    """The Drake plant's load cell (a mixin of :class:`robobk.plants.drake.DrakePlant`): the
    contact force from SceneGraph's contact results, the reading, and the halt on a contact
    beyond the limit, as the firmware's."""

    def _spoon_contact_n(self, qo) -> float:
        """The spoon's contact force: the deepest penetration of a tool geometry into another
        body, times the face's stiffness (the spoon and the arm are much stiffer)."""
        insp = qo.inspector()
        depth = 0.0
        for p in qo.ComputePointPairPenetration():
            if self._tool_frame_id in (insp.GetFrameId(p.id_A), insp.GetFrameId(p.id_B)):
                depth = max(depth, float(p.depth))
        return depth * FACE_STIFFNESS_N_PER_M

    def load_reading(self):
        """What the spoon's load cell reads now (a :class:`~robobk.plants.loadcell.LoadReading`)."""
        food = self.options.food_mass_kg if self.spoon_loaded else 0.0
        return self.cell.sample(self.t, food, self.contact_n)

    def _check_cell(self):
        """As the firmware: a force beyond the contact limit halts and turns the drives off."""
        if not self.cell_halts:
            return
        r = self.load_reading()
        if not r.healthy:
            if not self._cell_reported:
                self._cell_reported = True
                self._emit("fault", code="LOADCELL")
            return
        limit = self._limits.contact_limit_n
        if abs(r.newtons) <= limit:
            return
        if not self._contact_latched:
            self._contact_latched = True
            self._emit("fault", code="CONTACT", force_n=round(r.newtons, 3), limit_n=limit)
        if self._drives:
            self.estop()

    def enable_drives(self) -> None:
        self._contact_latched = False
        super().enable_drives()
