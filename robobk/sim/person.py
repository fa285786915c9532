"""The simulated person: where the mouth is, how the head moves, what the person does.

A person script is data (``models/person*.yaml``), loaded with validation.
Triggers are things a person can observe: the time, the robot's state (its
status display shows the net's place), the spoon's distance to the mouth.

Behaviours (``do``)
-------------------
``press_estop`` / ``release_estop``
    The emergency-stop button (plant events ``estop_pressed`` / ``estop_released``).
``ask_pause`` / ``press_start``
    The pause and start/confirm buttons (``pause_requested`` / ``start_requested``).
``turn_away``
    The face turns away for ``duration_s`` (no face in the camera's view).
``turn_head``
    The head turns ``yaw_deg`` (±60°; + to the person's left, about the vertical through
    the head's centre) for ``duration_s``, in and back over ``TURN_S`` (0.5 s): the face stays
    in view, seen obliquely, and the mouth moves with it.
``leave_view``
    The person leaves for ``duration_s`` (``null``: for good): the head moves
    ``away_m`` back, the face is not visible.
``overload``
    The person pushes against the arm (or the spoon jams): an external torque
    ``torque_Nm`` on joint ``joint`` for ``duration_s``; a stepper that cannot
    deliver it stalls.
``refuse_bite``
    The next time the spoon is offered the person does not take the food.
``lunge``
    The head moves towards the spoon (the direction from the mouth to it when the lunge
    starts) at ``speed_mps`` — fast for a lunge, slow for leaning in — at most ``reach_m``;
    when the face meets the spoon it stops there, pressing with ``push_n`` (the head as
    the face's spring of ISO/TS 15066, so the plant's contact reads that force), for
    ``duration_s`` from the start (``null``: for good), then goes back as fast.  The plant
    tells the person the gap between the head and the spoon's bowl at every step
    (:meth:`PersonState.advance_lunge`).
``caregiver_enters`` / ``caregiver_leans``
    The caregiver (``caregiver``, below) walks in to where she stands, for
    ``duration_s`` (``null``: she stays), or leans in towards the person for
    ``duration_s``.

The caregiver (a second face the camera may see)
------------------------------------------------
``caregiver`` (default none) puts a second person beside the seat: her head's
centre ``stand_m`` (world, m), reached in ``walk_s`` from ``from_m`` (out of
view); leaning in moves her head by ``lean_m`` over ``lean_s``.  Without a
``caregiver_enters`` behaviour she stands there from the start.  The Drake
plant renders her (``models/scene/caregiver.sdf``: a photograph on a quad, like
the person's face); she never touches anything, and the robot must never
take her face for the person's (docs/vision.md).

The mouth (what the arm camera sees on the face)
------------------------------------------------
It opens for a loaded spoon within ``mouth_open_within_m`` of it and, with
``open_mouth_for_bite`` ("open your mouth for the next bite"), when the person
is ready for the next bite: the status display has shown ``place`` (the spoon
held loaded in front of the face, X4) for ``after_s``.  It then stays open
while the spoon is loaded and the face turned to the arm, at most
``hold_open_s``, and closes on the spoon when the person takes the bite.

Examples
--------
>>> p = load_person("turn_away")            # models/person_turn_away.yaml
>>> p.bite_delay_s > 0
True
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Optional

import numpy as np

from ..config.schema import load_data_yaml, load_dataclass

__all__ = ["HeadMotion", "MouthCue", "Trigger", "Behaviour", "PersonScript", "load_person", "PersonState",
           "PERSON_FILE", "person_file", "Caregiver"]

from ..config.paths import MODELS_DIR as MODELS  # noqa: E402
PERSON_FILE = MODELS / "person.yaml"

Do = Literal["press_estop", "release_estop", "ask_pause", "press_start", "turn_away",
             "leave_view", "overload", "refuse_bite", "caregiver_enters", "caregiver_leans",
             "turn_head", "lunge"]

#: a head turn (``turn_head``) takes this long to reach its angle, and to come back
TURN_S = 0.5


@dataclass(frozen=True)
class HeadMotion:
    """Small sinusoidal head sway of the mouth point, per world axis."""

    amplitude_m: tuple[float, float, float] = (0.002, 0.002, 0.002)
    period_s: tuple[float, float, float] = (6.0, 8.0, 7.0)

    def __post_init__(self):
        if any(a < 0 for a in self.amplitude_m):
            raise ValueError(f"amplitudes must be >= 0, found {list(self.amplitude_m)}")
        if any(p <= 0 for p in self.period_s):
            raise ValueError(f"periods must be > 0, found {list(self.period_s)}")


@dataclass(frozen=True)
class MouthCue:
    """When the person opens the mouth for the next bite (see the module notes)."""

    place: str = "X4"              # the status display shows this place ...
    after_s: float = 1.0           # ... this long, with a loaded spoon: the mouth opens
    hold_open_s: float = 30.0      # held open at most this long (then closed until the next time)

    def __post_init__(self):
        if not (self.after_s >= 0 and self.after_s < float("inf")):
            raise ValueError(f"after_s must be a finite number >= 0, found {self.after_s}")
        if not (self.hold_open_s > 0 and self.hold_open_s < float("inf")):
            raise ValueError(f"hold_open_s must be a finite number > 0, found {self.hold_open_s}")


@dataclass(frozen=True)
class Trigger:
    """When a behaviour starts: every given condition must hold, then ``after_s`` passes.

    ``place`` with ``visit`` (the k-th time the robot enters the place),
    ``at_s`` (simulated time), ``spoon_within_m`` (spoon-to-mouth distance).
    """

    place: Optional[str] = None
    visit: int = 1
    at_s: Optional[float] = None
    spoon_within_m: Optional[float] = None
    after_s: float = 0.0

    def __post_init__(self):
        if self.place is None and self.at_s is None and self.spoon_within_m is None:
            raise ValueError("a trigger needs place, at_s or spoon_within_m")
        if self.visit < 1:
            raise ValueError(f"visit counts from 1, found {self.visit}")
        if self.after_s < 0:
            raise ValueError(f"after_s must be >= 0, found {self.after_s}")


@dataclass(frozen=True)
class Behaviour:
    """One scripted act; see the module notes for ``do``."""

    do: Do
    when: Trigger
    duration_s: Optional[float] = None
    joint: Literal["J1", "J2", "J3", "J4"] = "J2"
    torque_Nm: float = 0.0
    away_m: float = 0.6
    yaw_deg: float = 0.0
    speed_mps: float = 0.3        # lunge: the head's speed towards the spoon
    push_n: float = 10.0          # ... the force it presses the spoon with
    reach_m: float = 0.06         # ... the farthest it goes (the seated torso: the table)

    def __post_init__(self):
        if not 0 < self.speed_mps <= 2.0:
            raise ValueError(f"speed_mps must be within (0, 2], found {self.speed_mps}")
        if not 0 <= self.push_n <= 200.0:
            raise ValueError(f"push_n must be within 0..200, found {self.push_n}")
        if not 0 < self.reach_m <= 0.3:
            raise ValueError(f"reach_m must be within (0, 0.3], found {self.reach_m}")
        if self.duration_s is not None and not self.duration_s > 0:
            raise ValueError(f"duration_s must be > 0 (or null: for good), found {self.duration_s}")
        if not self.away_m >= 0:
            raise ValueError(f"away_m must be >= 0, found {self.away_m}")
        if not abs(self.torque_Nm) < float("inf"):
            raise ValueError(f"torque_Nm must be a finite number, found {self.torque_Nm}")
        if not abs(self.yaw_deg) <= 60.0:
            raise ValueError(f"yaw_deg must be within -60..60, found {self.yaw_deg}")


@dataclass(frozen=True)
class Caregiver:
    """A caregiver standing beside the seat (see the module notes); world frame, metres."""

    stand_m: tuple[float, float, float] = (0.46, 0.17, 0.36)
    from_m: tuple[float, float, float] = (0.46, 0.80, 0.36)
    walk_s: float = 2.0
    lean_m: tuple[float, float, float] = (-0.03, -0.04, -0.03)
    lean_s: float = 1.0

    def __post_init__(self):
        for k in ("walk_s", "lean_s"):
            if not (getattr(self, k) > 0 and getattr(self, k) < float("inf")):
                raise ValueError(f"{k} must be a finite number > 0, found {getattr(self, k)}")
        for k in ("stand_m", "from_m", "lean_m"):
            v = getattr(self, k)
            if len(v) != 3 or not all(abs(float(x)) < 10 for x in v):
                raise ValueError(f"{k} must be 3 numbers within 10 m, found {list(v)}")


@dataclass(frozen=True)
class PersonScript:
    """A person sitting in front of the arm (mouth position from the scene)."""

    name: str = "cooperative"
    description: str = ""
    bite_delay_s: float = 1.5
    bite_reach_m: float = 0.08
    mouth_open_within_m: float = 0.15   # the mouth opens for a loaded spoon this near
    open_mouth_for_bite: Optional[MouthCue] = field(default_factory=MouthCue)  # None: never
    head_motion: HeadMotion = field(default_factory=HeadMotion)
    behaviours: list[Behaviour] = field(default_factory=list)
    caregiver: Optional[Caregiver] = None   # a second person beside the seat (None: nobody)

    def __post_init__(self):
        if self.bite_delay_s < 0:
            raise ValueError(f"bite_delay_s must be >= 0, found {self.bite_delay_s}")
        if self.bite_reach_m <= 0:
            raise ValueError(f"bite_reach_m must be > 0, found {self.bite_reach_m}")


def person_file(name_or_path) -> Path:
    """``"estop"`` → ``models/person_estop.yaml``; a path stays a path."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    cand = MODELS / f"person_{name_or_path}.yaml"
    return cand if cand.exists() or name_or_path != "cooperative" else PERSON_FILE


def load_person(path=None) -> PersonScript:
    """Load a person script (default ``models/person.yaml``); errors name file and line."""
    from ..errors import DataFileError

    p = person_file(path) if path is not None else PERSON_FILE
    doc = load_data_yaml(p)
    try:
        return load_dataclass(PersonScript, doc, ("person",))
    except DataFileError as exc:
        # a range check of the whole script names its field first: point at that key's line
        key = str(exc.found).split(" ", 1)[0]
        body = doc.data.get("person") if isinstance(doc.data, dict) else None
        if isinstance(body, dict) and key in body:
            raise DataFileError(exc.file, f"{doc.where(('person', key))} (person.{key})",
                                exc.expected, exc.found) from None
        raise


class PersonState:
    """The person as the simulation runs it: fires behaviours, sways, takes bites.

    ``step(t, place, spoon_pos, spoon_speed, spoon_loaded)`` returns the plant
    event names the person causes at ``t``.
    """

    def __init__(self, script: PersonScript, X_W_person, mouth_offset, rng=None):
        self.script = script
        self.home = np.asarray(X_W_person, dtype=float)     # head centre in world (3,)
        self.mouth_offset = np.asarray(mouth_offset, dtype=float)
        self.rng = np.random.default_rng(rng)
        self.phase = self.rng.uniform(0, 2 * np.pi, 3)
        self.visits: dict[str, int] = {}
        self.place = None
        self._armed: list[tuple[int, float]] = []   # (behaviour index, due time)
        self._done: set[int] = set()
        self.facing = True
        self.present = True
        self._face_back_at = None
        self._back_at = None
        self.overload = None          # (joint index, torque, until)
        self.refuse_next = False
        self._near_since = None
        self.bites_taken = 0
        self._away = 0.0
        self.mouth_open = False       # opens for a loaded spoon coming near, closes on the bite
        self._cue_since = None        # open_mouth_for_bite: its place shown (loaded spoon) since
        self._opened_at = None        # ... the mouth opened for the next bite at
        carer = script.caregiver
        enters = any(b.do == "caregiver_enters" for b in script.behaviours)
        self._carer_in = -1e9 if carer is not None and not enters else None  # walked in at
        self._carer_out = None        # walks out at
        self._lean = None             # (leans in at, leans back at or None)
        self._turn = None             # turn_head: (at, back at or None, yaw rad)
        self._lunge = None            # lunge: dict(b, t, until, dir), while the head is out
        self.lunge_s = 0.0            # ... how far it has come (m)
        self._spoon_seen = None       # where the spoon was at the last step (world)

    # -- geometry ---------------------------------------------------------------
    def head_position(self, t: float) -> np.ndarray:
        if self._lunge is not None:      # a lunge holds the sway where it was at its start
            pos = self.home + self._lunge["sway"] + self.lunge_s * self._lunge["dir"]
        else:
            pos = self.home + self._sway(t)
        if not self.present:
            pos = pos + np.array([self._away, 0.0, 0.0])
        return pos

    def _sway(self, t: float) -> np.ndarray:
        hm = self.script.head_motion
        return np.asarray(hm.amplitude_m) * np.sin(2 * np.pi * t / np.asarray(hm.period_s) + self.phase)

    def head_yaw(self, t: float) -> float:
        """The head's turn about the vertical (rad; ``turn_head``), 0 when facing ahead."""
        if self._turn is None or t < self._turn[0]:
            return 0.0
        at, back, yaw = self._turn
        k = min(1.0, (t - at) / TURN_S)
        if back is not None and t >= back:
            k = max(0.0, 1.0 - (t - back) / TURN_S)
        return yaw * k

    def mouth(self, t: float) -> np.ndarray:
        a = self.head_yaw(t)
        if a == 0.0:
            return self.head_position(t) + self.mouth_offset
        c, s = np.cos(a), np.sin(a)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return self.head_position(t) + R @ self.mouth_offset

    def caregiver_head(self, t: float):
        """The caregiver's head centre (world) at ``t``, or ``None`` while she is away."""
        c = self.script.caregiver
        if c is None or self._carer_in is None or t < self._carer_in:
            return None
        stand, away = np.asarray(c.stand_m, float), np.asarray(c.from_m, float)
        ease = lambda x: float(np.clip(x, 0.0, 1.0)) ** 2 * (3 - 2 * float(np.clip(x, 0.0, 1.0)))  # noqa: E731
        if t - self._carer_in < c.walk_s:
            pos = away + ease((t - self._carer_in) / c.walk_s) * (stand - away)
        else:
            pos = stand
        if self._carer_out is not None and t >= self._carer_out:
            s = (t - self._carer_out) / c.walk_s
            if s >= 1.0:
                return None
            pos = stand + ease(s) * (away - stand)
        if self._lean is not None and t >= self._lean[0]:
            k = ease((t - self._lean[0]) / c.lean_s)
            if self._lean[1] is not None and t >= self._lean[1]:
                k = 1.0 - ease((t - self._lean[1]) / c.lean_s)
            pos = pos + k * np.asarray(c.lean_m, float)
        return pos

    @property
    def face_visible(self) -> bool:
        return self.facing and self.present

    # -- behaviour --------------------------------------------------------------
    def observe_place(self, place: str) -> None:
        """The robot's status display shows ``place`` (the net's marked place)."""
        if place != self.place:
            self.place = place
            self.visits[place] = self.visits.get(place, 0) + 1

    @property
    def lunging(self) -> bool:
        """The head is out on a lunge (or on its way back)."""
        return self._lunge is not None

    def advance_lunge(self, t: float, gap_m: float | None, normal=None) -> None:
        """Move the lunging head to time ``t``, ``gap_m`` (m) from the spoon's bowl now (None:
        none in reach; ``normal``: the unit vector from the head to the bowl's nearest point):
        forward at its speed, never further than the gap along its way plus the indentation
        that presses with ``push_n``; back once its time is up.  (It holds the sway from its
        start: a head leaning into a spoon does not sway through it.)"""
        from ..plants.loadcell import FACE_STIFFNESS_N_PER_M

        L = self._lunge
        if L is None:
            return
        b, dt = L["b"], max(0.0, t - L["t"])
        L["t"] = t
        if L["until"] is not None and t >= L["until"]:
            self.lunge_s = max(0.0, self.lunge_s - b.speed_mps * dt)
            if self.lunge_s == 0.0:
                self._lunge = None
            return
        ds = min(b.speed_mps * dt, b.reach_m - self.lunge_s)
        if gap_m is not None:
            cos = 1.0 if normal is None else max(0.2, float(np.dot(L["dir"], normal)))
            ds = min(ds, (gap_m + b.push_n / FACE_STIFFNESS_N_PER_M) / cos)
        self.lunge_s = max(0.0, self.lunge_s + ds)

    def step(self, t, spoon_pos, spoon_speed, spoon_loaded) -> list[str]:
        events = []
        self._spoon_seen = np.asarray(spoon_pos, dtype=float)
        dist = float(np.linalg.norm(np.asarray(spoon_pos) - self.mouth(t)))
        for i, b in enumerate(self.script.behaviours):
            if i in self._done or any(i == j for j, _ in self._armed):
                continue
            w = b.when
            ok = True
            if w.place is not None:
                ok &= self.place == w.place and self.visits.get(w.place, 0) >= w.visit
            if w.at_s is not None:
                ok &= t >= w.at_s
            if w.spoon_within_m is not None:
                ok &= dist <= w.spoon_within_m
            if ok:
                self._armed.append((i, t + w.after_s))
        for i, due in list(self._armed):
            if t >= due:
                self._armed.remove((i, due))
                self._done.add(i)
                events += self._do(self.script.behaviours[i], t)
        if self._face_back_at is not None and t >= self._face_back_at:
            self.facing, self._face_back_at = True, None
        if self._back_at is not None and t >= self._back_at:
            self.present, self._back_at = True, None
        if self.overload is not None and self.overload[2] is not None and t >= self.overload[2]:
            self.overload = None
        # the mouth opens for a loaded spoon within mouth_open_within_m, or for the next bite
        ready = self._ready_for_bite(t, spoon_loaded)
        self.mouth_open = bool(spoon_loaded and self.face_visible
                               and (ready or dist <= self.script.mouth_open_within_m))
        # bites: a loaded spoon held (nearly) still within reach of a facing person
        if spoon_loaded and self.face_visible and dist <= self.script.bite_reach_m and spoon_speed < 0.005:
            if self._near_since is None:
                self._near_since = t
            if t - self._near_since >= self.script.bite_delay_s:
                self._near_since = None
                if self.refuse_next:
                    self.refuse_next = False
                else:
                    self.bites_taken += 1
                    self.mouth_open, self._opened_at = False, None    # closes on the spoon
                    events.append("bite_taken")
        else:
            self._near_since = None
        return events

    def _ready_for_bite(self, t, spoon_loaded) -> bool:
        """``open_mouth_for_bite``: is the mouth open for the next bite now?"""
        cue = self.script.open_mouth_for_bite
        if cue is None:
            return False
        if not (spoon_loaded and self.face_visible):
            self._cue_since = self._opened_at = None
            return False
        if self._opened_at is not None:
            if t - self._opened_at < cue.hold_open_s:
                return True
            self._cue_since = None          # tired: closed until the place is shown again
            if self.place == cue.place:
                return False
            self._opened_at = None
        if self.place != cue.place:
            self._cue_since = None
            return False
        if self._cue_since is None:
            self._cue_since = t
        if t - self._cue_since >= cue.after_s:
            self._opened_at = t
            return True
        return False

    def _do(self, b: Behaviour, t) -> list[str]:
        until = None if b.duration_s is None else t + b.duration_s
        if b.do == "press_estop":
            return ["estop_pressed"]
        if b.do == "release_estop":
            return ["estop_released"]
        if b.do == "ask_pause":
            return ["pause_requested"]
        if b.do == "press_start":
            return ["start_requested"]
        if b.do == "turn_away":
            self.facing, self._face_back_at = False, until
        elif b.do == "leave_view":
            self.present, self._back_at, self._away = False, until, b.away_m
        elif b.do == "overload":
            self.overload = (int(b.joint[1]) - 1, b.torque_Nm, until)
        elif b.do == "refuse_bite":
            self.refuse_next = True
        elif b.do == "caregiver_enters":
            self._carer_in, self._carer_out = t, until
        elif b.do == "caregiver_leans":
            self._lean = (t, until)
        elif b.do == "turn_head":
            self._turn = (t, until, float(np.radians(b.yaw_deg)))
        elif b.do == "lunge" and self._lunge is None:
            d = self._spoon_seen - self.mouth(t)
            n = float(np.linalg.norm(d))
            if n > 1e-6:
                self._lunge = {"b": b, "t": t, "until": until, "dir": d / n,
                               "sway": self._sway(t)}
        return []
