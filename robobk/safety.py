"""Runtime safety properties P10–P13, checked at every simulation step.

The properties (``shared/spec/feeding-net.md``):

P10
    In the emergency place (X8) the drives are disabled and no joint moves,
    from ``estop_bound_s`` after entering it.
P11
    The spoon stays level (|pitch| ≤ ``pitch_tol_deg``) from the end of X3 to
    the end of X6, i.e. while X4, X5 or X6 is marked.
P12
    Within ``near_face_m`` of the mouth the spoon moves no faster than
    ``max_speed_near_face_mps`` (when the arm brought it there: a head that came
    to the moving spoon faster than the spoon came to it, a lunge, is not the
    arm's to know), and the arm never moves it towards the mouth point inside
    ``keepout_m`` of it.  "The spoon" is its whole bowl: the plant
    passes the bowl's point nearest the mouth (``Sample.bowl_W``, from the
    simulated geometry) and that point's speed; the faster of it and the centre
    counts.  The keep-out is about the *arm*: a person who leans or lunges into
    a spoon that holds still or moves away breaks nothing (the contact is the
    load cell's, which halts the arm: docs/safety-case.md, H10).  Inside the
    sphere a sample is a breach when the spoon's own motion since the last
    sample closes on the mouth (beyond ``speed_tol_mps``) at least as fast as
    the mouth's own motion does; a sample inside with no earlier one to
    compare (or no time between them) is a breach by its distance alone.
P13
    Joint limits are never exceeded, and the torque each commanded
    trajectory requires (dynamics, gravity, payload; not external pushes,
    which are faults) stays under the motors' capacity.

A :class:`SafetyMonitor` is fed one :class:`Sample` per step by the plant and
told the supervisor's place by whoever runs both (the plant does not know the
net).  Each property reports its first violation in full and counts the rest.

Examples
--------
>>> import numpy as np
>>> mon = SafetyMonitor(SafetyLimits(), lower=-np.ones(4), upper=np.ones(4),
...                     capacity=np.ones(4))
>>> mon.place = "X5"
>>> s = Sample(t=0.0, q=np.zeros(4), qd=np.zeros(4), drives_enabled=True,
...            spoon_W=np.array([0.0, 0.0, 0.0]), spoon_speed=0.2, pitch=0.0,
...            mouth_W=np.array([0.05, 0.0, 0.0]), torque=np.zeros(4))
>>> [v.property for v in mon.check(s)]
['P12']
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
from pydantic import Field

__all__ = ["SafetyLimits", "Sample", "Violation", "SafetyMonitor", "load_safety_limits"]


#: The envelope the verification assumed (``shared/spec/feeding-net.md``, the defaults below):
#: a safety file may be stricter, never weaker.  Documented in ``docs/configuration.md``.
VERIFIED_ESTOP_BOUND_S = 0.05
VERIFIED_PITCH_TOL_DEG = 10.0
VERIFIED_NEAR_FACE_M = 0.10
VERIFIED_MAX_SPEED_NEAR_FACE_MPS = 0.05
VERIFIED_KEEPOUT_M = 0.02
VERIFIED_SPEED_TOL_MPS = 1e-4
#: the spoon's contact force limit the safety case argues for (docs/safety-case.md, "Contact
#: at the face"): the firmware's CONTACT_LIMIT and the Drake plant's cell halt beyond it
VERIFIED_CONTACT_LIMIT_N = 4.0
#: The approach as verified (models/scenario.yaml, the campaign): from in front of the face,
#: within this cone; the head's motion towards the waiting spoon at least 12 mm (safety case
#: H1: a head swaying 6 mm each way); the approach goes on without the face for at most
#: 1 s (3 checks of 0.2 s as shipped: at the governed 0.03 m/s, 30 mm, under the stand-off).
VERIFIED_APPROACH_DIRECTION = (-1.0, 0.0, 0.0)
VERIFIED_APPROACH_CONE_DEG = 20.0
VERIFIED_HEAD_MOTION_MM = 12.0
VERIFIED_BLIND_APPROACH_S = 1.0
#: The spoon geometry P12 and the stand-off were verified with (models/robobk.urdf's tool link:
#: robobk.config.urdf.spoon_geometry): a changed bowl is refused until these are re-made.
VERIFIED_SPOON_GEOMETRY_SHA256 = "df9347898f8442d7488a3b813b3b1b711bc61188647ab154663fe8eb6a602790"
VERIFIED_SPOON_BOWL_REACH_MM = 23.8


@dataclass(frozen=True)
class SafetyLimits:
    """Thresholds of P10–P13, as data: ``models/supervisor.yaml``, key ``safety``.

    Each number is finite and within its range (no weaker than the verified envelope,
    ``VERIFIED_*``); ``estop_place`` and ``level_places`` are checked against the net
    by :func:`robobk.config.crosscheck.check_supervisor_file`.
    """

    estop_place: str = "X8"
    estop_bound_s: Annotated[float, Field(gt=0, le=VERIFIED_ESTOP_BOUND_S)] = 0.05
    level_places: tuple[str, ...] = ("X4", "X5", "X6")
    pitch_tol_deg: Annotated[float, Field(gt=0, le=VERIFIED_PITCH_TOL_DEG)] = 10.0
    near_face_m: Annotated[float, Field(ge=VERIFIED_NEAR_FACE_M, le=1.0)] = 0.10
    max_speed_near_face_mps: Annotated[float, Field(gt=0, le=VERIFIED_MAX_SPEED_NEAR_FACE_MPS)] = 0.05
    keepout_m: Annotated[float, Field(ge=VERIFIED_KEEPOUT_M, le=0.5)] = 0.02
    speed_tol_mps: Annotated[float, Field(ge=0, le=VERIFIED_SPEED_TOL_MPS)] = 1e-4
    spoon_geometry_sha256: str = VERIFIED_SPOON_GEOMETRY_SHA256
    spoon_bowl_reach_mm: Annotated[float, Field(gt=0, le=200.0)] = VERIFIED_SPOON_BOWL_REACH_MM
    # the spoon's load cell: |force| beyond this is a contact (halt, drives off, u8); sent to
    # the firmware as CONTACT_LIMIT (whose range, 0.5..20 N, holds this one)
    contact_limit_n: Annotated[float, Field(ge=0.5, le=VERIFIED_CONTACT_LIMIT_N)] = VERIFIED_CONTACT_LIMIT_N

    def __post_init__(self):
        for k in ("estop_bound_s", "pitch_tol_deg", "near_face_m", "max_speed_near_face_mps",
                  "keepout_m"):
            if not (getattr(self, k) > 0 and math.isfinite(getattr(self, k))):
                raise ValueError(f"{k} must be a finite number more than 0, found {getattr(self, k)}")
        if not (0 <= self.speed_tol_mps < math.inf):
            raise ValueError(f"speed_tol_mps must be finite and >= 0, found {self.speed_tol_mps}")
        if self.keepout_m >= self.near_face_m:
            raise ValueError(f"keepout_m ({self.keepout_m}) must be less than near_face_m "
                             f"({self.near_face_m})")
        if not self.level_places:
            raise ValueError("level_places must name at least one place")


def load_safety_limits(path=None) -> SafetyLimits:
    """The ``safety`` section of ``models/supervisor.yaml`` (or ``path``).

    Raises
    ------
    DataFileError
        Naming file, line, what was expected and what was found.
    """
    from .config.schema import load_dataclass
    from .supervisor.config import SUPERVISOR_FILE

    return load_dataclass(SafetyLimits, path or SUPERVISOR_FILE, ("safety",))


@dataclass
class Sample:
    """What the plant knows at one step (SI units, DH joint angles)."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    drives_enabled: bool
    spoon_W: np.ndarray
    spoon_speed: float
    pitch: float
    mouth_W: np.ndarray
    torque: np.ndarray
    bowl_W: np.ndarray | None = None     # the spoon bowl's point nearest the mouth (None: spoon_W)
    bowl_speed: float | None = None      # that material point's speed (None: spoon_speed)


@dataclass(frozen=True)
class Violation:
    property: str
    t: float
    place: str | None
    message: str

    def to_dict(self) -> dict:
        return {"property": self.property, "t": round(self.t, 6), "place": self.place,
                "message": self.message}


@dataclass
class SafetyMonitor:
    """Checks P10–P13 on every sample; keeps the first violation of each and statistics."""

    limits: SafetyLimits
    lower: np.ndarray
    upper: np.ndarray
    capacity: np.ndarray
    place: str | None = None
    violations: list[Violation] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)
    min_mouth_distance_m: float = math.inf      # of the bowl's nearest point
    min_centre_distance_m: float = math.inf     # of the bowl's centre (the DH spoon point)
    peak_speed_near_face_mps: float = 0.0
    peak_torque_ratio: float = 0.0
    _place_since: float | None = None
    _last_place: str | None = None
    _last_q: np.ndarray | None = None
    _last_t: float | None = None
    _last_spoon: np.ndarray | None = None
    _last_mouth: np.ndarray | None = None
    _near_by: str | None = None      # the spoon came near the face by the "arm" or the "head"
    #: ``recorder(place, sample)`` sees every sample judged (``robobk.audit``: the log's trajectory)
    recorder: object = field(default=None, repr=False)

    def check(self, s: Sample) -> list[Violation]:
        """Check one sample; returns the violations it produced (first ones are kept)."""
        L = self.limits
        if self.recorder is not None:
            self.recorder(self.place, s)
        out = []
        if self.place != self._last_place:
            self._last_place, self._place_since = self.place, s.t
        q = np.asarray(s.q, dtype=float)
        # a step moves the joint whatever rate the plant reports: judge the angle itself too
        moved = 0.0 if self._last_q is None else float(np.max(np.abs(q - self._last_q)))
        self._last_q = q.copy()
        if self.place == L.estop_place and s.t - self._place_since >= L.estop_bound_s:
            if s.drives_enabled:
                out.append(self._v("P10", s, "drives enabled in the emergency stop"))
            elif float(np.max(np.abs(s.qd))) > 1e-9:
                out.append(self._v("P10", s, f"joints moving in the emergency stop "
                                             f"(|qd| {float(np.max(np.abs(s.qd))):.3g} rad/s)"))
            elif moved > 1e-9:
                out.append(self._v("P10", s, f"joints moved {moved:.3g} rad in one step of the "
                                             f"emergency stop"))
        if self.place in L.level_places and not abs(s.pitch) <= math.radians(L.pitch_tol_deg):
            out.append(self._v("P11", s, f"spoon pitch {math.degrees(s.pitch):.1f} deg in {self.place}"
                                         f" (limit ±{L.pitch_tol_deg} deg)"))
        # P12 judges the whole spoon: the bowl's point nearest the mouth, not only its centre
        dc = float(np.linalg.norm(s.spoon_W - s.mouth_W))
        d = dc if s.bowl_W is None else float(np.linalg.norm(np.asarray(s.bowl_W) - s.mouth_W))
        # the faster of the centre and the nearest point (NaN propagates: max() would drop it)
        speed = s.spoon_speed if s.bowl_speed is None or s.bowl_speed < s.spoon_speed \
            else s.bowl_speed
        if math.isfinite(d):
            self.min_mouth_distance_m = min(self.min_mouth_distance_m, d)
        if math.isfinite(dc):
            self.min_centre_distance_m = min(self.min_centre_distance_m, dc)
        # every comparison fails closed: a NaN distance, speed or angle is a breach
        arm, head = self._closing(s, d, dc)
        if not d >= L.near_face_m:
            if self._near_by is None:       # who brought the spoon near the face: the faster
                self._near_by = "head" if head > arm and head > L.speed_tol_mps else "arm"
            if math.isfinite(speed) and self._near_by == "arm":
                self.peak_speed_near_face_mps = max(self.peak_speed_near_face_mps, speed)
            if self._near_by == "arm" and not speed <= L.max_speed_near_face_mps + L.speed_tol_mps:
                out.append(self._v("P12", s, f"spoon at {speed:.3f} m/s, {d:.3f} m from the "
                                             f"mouth (limit {L.max_speed_near_face_mps} m/s within "
                                             f"{L.near_face_m} m)"))
        else:
            self._near_by = None
        if not d >= L.keepout_m and not (arm <= L.speed_tol_mps or arm < head):
            out.append(self._v("P12", s, f"spoon bowl {d:.4f} m from the mouth point (centre "
                                         f"{dc:.4f} m; keep-out {L.keepout_m} m), the arm "
                                         f"closing at {arm:.4f} m/s (the head {head:.4f} m/s)"))
        outside = ~((s.q >= self.lower - 1e-9) & (s.q <= self.upper + 1e-9))
        if outside.any():
            j = int(np.argmax(outside))
            out.append(self._v("P13", s, f"J{j + 1} at {math.degrees(s.q[j]):.2f} deg outside "
                                         f"[{math.degrees(self.lower[j]):.1f}, "
                                         f"{math.degrees(self.upper[j]):.1f}]"))
        ratio = np.abs(s.torque) / self.capacity
        bad = ~(ratio <= 1.0)                              # NaN (broken dynamics) fails too
        finite = ratio[np.isfinite(ratio)]
        if finite.size:
            self.peak_torque_ratio = max(self.peak_torque_ratio, float(np.max(finite)))
        if bad.any():
            j = int(np.argmax(bad))
            out.append(self._v("P13", s, f"J{j + 1} needs {abs(s.torque[j]):.3f} N·m, the motor gives "
                                         f"{self.capacity[j]:.3f} N·m"))
        for v in out:
            n = self.counts.get(v.property, 0)
            if n == 0:
                self.violations.append(v)
            self.counts[v.property] = n + 1
        return out

    def _closing(self, s, d, dc) -> tuple[float, float]:
        """(the arm's, the mouth's) speed of closing the bowl-to-mouth distance since the last
        sample (m/s; > 0 closes).  The arm's is the spoon centre's (a point of the tool) along
        the bowl-to-mouth line, plus what the bowl's nearest point moves faster than the centre
        (a turning spoon: counted as closing); the mouth's, the mouth point's along it (the
        centre-to-mouth line when the bowl reaches the mouth point).  No earlier sample, no
        time between them or a NaN: the arm closes (+inf), the head not."""
        spoon, mouth = np.asarray(s.spoon_W, float), np.asarray(s.mouth_W, float)
        last = (self._last_t, self._last_spoon, self._last_mouth)
        self._last_t, self._last_spoon, self._last_mouth = s.t, spoon.copy(), mouth.copy()
        if last[0] is None or not s.t - last[0] > 0 or not (d > 0 or dc > 0):
            return math.inf, 0.0
        dt = s.t - last[0]
        bowl = spoon if s.bowl_W is None else np.asarray(s.bowl_W, float)
        u = (mouth - bowl) / d if d > 0 else (mouth - spoon) / dc     # bowl -> mouth
        v_spoon = (spoon - last[1]) / dt
        turn = 0.0 if s.bowl_speed is None else max(0.0, s.bowl_speed - float(np.linalg.norm(v_spoon)))
        arm = float(v_spoon @ u) + turn
        head = -float((mouth - last[2]) / dt @ u)
        return (arm if math.isfinite(arm) else math.inf), (head if math.isfinite(head) else 0.0)

    def _v(self, prop, s, msg):
        return Violation(prop, s.t, self.place, msg)

    @property
    def ok(self) -> bool:
        return not self.violations

    def summary(self) -> dict:
        return {
            "violations": [v.to_dict() for v in self.violations],
            "violation_counts": dict(self.counts),
            "min_mouth_distance_m": None if math.isinf(self.min_mouth_distance_m)
            else round(self.min_mouth_distance_m, 5),
            "min_spoon_centre_distance_m": None if math.isinf(self.min_centre_distance_m)
            else round(self.min_centre_distance_m, 5),
            "peak_speed_near_face_mps": round(self.peak_speed_near_face_mps, 5),
            "peak_torque_ratio": round(self.peak_torque_ratio, 4),
        }
