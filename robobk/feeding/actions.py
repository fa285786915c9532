"""The feeding robot's place actions (what each place of the feeding net does).

Actions use only the :class:`~robobk.plants.Plant` protocol, a perception
(``meal.perception``: the detectors on pixels,
:class:`robobk.vision.perception.CameraPerception`, or the simulated sensor of
:mod:`robobk.sim.perception` when a simulation does not render), the
kinematics and the named poses,
so they run the same on the Drake plant and on the firmware.  Parameters are
data (``models/supervisor.yaml``, key ``feeding``; the feeding geometry comes
from ``models/scenario.yaml`` and ``models/poses.yaml``).

===========================  ======  ===================================================
action                       place   what it does, and the signal it offers
===========================  ======  ===================================================
``park``                     X0      enable the drives, move home
``search_food``              X1      look at the bowl (``look_at_bowl``, through ``via_deg`` when
                                     quicker); food seen → ``food_located``
``move_to_bowl``             X2      over the bowl, dip into the food at this bite's pick pose → ``u2``
``scoop``                    X3      drag and lift level to ``ready_to_pick``; weighed loaded → ``u3``
                                     (too little: again, then ``u10``; :mod:`robobk.feeding.load`)
``search_face``              X4      to ``detect`` (through ``via_deg`` when quicker), sweep J1 ±5°,
                                     ±15°…; IBVS on J1/J2
                                     (J4 keeps the spoon level); centred ≤ 20 px for 3 s → ``u4``
``approach_mouth``           X5      to the approach start, then a straight line at reduced speed
                                     to the stand-off → ``u5``; the face lost where the camera
                                     should see it → stop, ``u10`` (pause)
``hold_for_bite``            X6      hold still; the load drops (the person took the food) → ``u6``
``retract``                  X7      straight back to the approach start; more bites → ``u7``,
                                     else ``u10``
``emergency_stop``           X8      halt, drives off (the supervisor also calls ``estop``)
``hold_for_confirmation``    X9      decelerate and hold
``wait_for_person``          X10     look at the bowl, then at the person; food left and the face
                                     back → ``u7``
===========================  ======  ===================================================

A place entered by a resume (``u1`` out of X9: :func:`resumed`) finishes the step the pause
left from the arm's current joints (``_Moves.resume_plan``): the moves left, the interrupted
one rebuilt from where the arm stands; the approach draws its straight line again from where
the spoon stands; the face search starts over.  ``move_away`` (X5, X6 → X7) is the retract.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
from pydantic import Field

from ..kinematics import default_arm, inverse, spoon_position
from ..motion import JointTrajectory, cartesian_line, trapezoid
from ..config.urdf import spoon_bowl_reach
from ..supervisor.core import Action
from ..vision.triangulate import PlacementParams
from .load import HoldForBite, LoadParams, Weigh, cell_of  # noqa: F401 - HoldForBite: the table below

__all__ = ["FeedingParams", "Meal", "feeding_actions", "load_feeding_params", "spoon_bowl_reach",
           "ACTION_PLACES", "MOTION_ACTIONS"]

#: The places each action may run in (checked against the net's ``action`` fields and the
#: supervisor file's ``bindings`` before a run, robobk.config.crosscheck): each in its own
#: place, so no motion runs in the e-stop place X8 or the hold place X9 (P8, P10), only
#: ``park`` (the move home) in X0, and the approach only in X5 (after a scoop: P5).
ACTION_PLACES = {
    "park": ("X0",), "search_food": ("X1",), "move_to_bowl": ("X2",), "scoop": ("X3",),
    "search_face": ("X4",), "search_face_mouth": ("X4",), "approach_mouth": ("X5",),
    "hold_for_bite": ("X6",), "hold_for_bite_mouth": ("X6",), "retract": ("X7",),
    "emergency_stop": ("X8",), "hold_for_confirmation": ("X9",), "wait_for_person": ("X10",),
}
#: The actions that move the arm (the others hold it still or stop it).
MOTION_ACTIONS = frozenset({"park", "search_food", "move_to_bowl", "scoop", "search_face",
                            "search_face_mouth", "approach_mouth", "retract", "wait_for_person"})


@dataclass(frozen=True)
class FeedingParams:
    """Tuning of the feeding actions (``models/supervisor.yaml``, key ``feeding``)."""

    ibvs_gain_rad_per_px: Annotated[float, Field(gt=0, le=0.01)] = 0.0005
    ibvs_period_s: Annotated[float, Field(gt=0, le=5.0)] = 0.2
    ibvs_gain_j2_rad_per_px: Annotated[float | None, Field(gt=0, le=0.01)] = None   # None: J1's
    ibvs_max_step_deg: Annotated[float, Field(gt=0, le=90.0)] = 30.0
    ibvs_jacobian_gain: Annotated[float | None, Field(gt=0, le=1.0)] = None   # None: fixed gains
    centred_px: Annotated[float, Field(gt=0, le=500.0)] = 20.0
    centred_hold_s: Annotated[float, Field(ge=0, le=60.0)] = 3.0
    sweep_deg: tuple[Annotated[float, Field(ge=-180, le=180)], ...] = (
        5.0, -5.0, 15.0, -15.0, 25.0, -25.0, 35.0, -35.0)
    sweep_dwell_s: Annotated[float, Field(gt=0, le=60.0)] = 0.6
    scoop_lift_mm: Annotated[float, Field(ge=0, le=200.0)] = 15.0
    scoop_drag_mm: Annotated[float, Field(ge=0, le=200.0)] = 15.0
    scoop_retries: Annotated[int, Field(ge=0, le=20)] = 2
    person_back_s: Annotated[float, Field(ge=0, le=600.0)] = 1.0
    picks: Annotated[tuple[str, ...], Field(min_length=1)] = ("pick_1", "pick_2", "pick_3")
    # the speed governor's zone and speeds: checked against the safety section (P12) by
    # robobk.config.crosscheck (the zone covers P12's, the speeds stay under its limit)
    near_face_m: Annotated[float, Field(gt=0, le=1.0)] = 0.10
    near_face_margin_m: Annotated[float, Field(ge=0, le=0.5)] = 0.02
    near_face_speed_mps: Annotated[float, Field(gt=0, le=1.0)] = 0.03
    via_deg: tuple[float, float, float, float] = (-30.0, 110.0, -110.0, 0.0)
    # checks (every ibvs_period_s) without the face that pause the approach: at least one, and
    # checks x ibvs_period_s within robobk.safety.VERIFIED_BLIND_APPROACH_S (crosscheck)
    approach_lost_checks: Annotated[int, Field(ge=1, le=50)] = 3
    # the placed mouth's error bound (mm, along the approach): the measured p99 of the fused
    # placement plus the calibration's residual; the pre-run stand-off check adds it to its sum
    placement_error_mm: Annotated[float, Field(gt=0, le=50.0)] = 10.0
    placement: PlacementParams = field(default_factory=PlacementParams)
    load: LoadParams = field(default_factory=LoadParams)

    def __post_init__(self):
        for k in ("ibvs_gain_rad_per_px", "ibvs_period_s", "centred_px", "sweep_dwell_s",
                  "near_face_m", "near_face_speed_mps"):
            if not (getattr(self, k) > 0 and math.isfinite(getattr(self, k))):
                raise ValueError(f"{k} must be a finite number > 0, found {getattr(self, k)}")
        if not self.centred_hold_s >= 0:
            raise ValueError(f"centred_hold_s must be >= 0, found {self.centred_hold_s}")
        if not self.picks:
            raise ValueError("picks must name at least one pose")


@dataclass
class Meal:
    """What the actions share over a meal."""

    bites: int
    poses: dict
    scenario: object
    params: FeedingParams = field(default_factory=FeedingParams)
    arm: object = None
    bites_delivered: int = 0
    scoops: int = 0
    face: object = None                   # the last FaceDetection that centred
    mouth: object = None                  # nominal mouth point (for the speed governor)
    bite_times: list = field(default_factory=list)
    spoon_reach_m: float | None = None    # the bowl's farthest point from its centre (None: URDF)
    perception: object = None             # face(frame, q), food(frame, q): required, never a default
    faces_lost: int = 0                   # approaches paused because the face was lost
    placement: object = None              # the last robobk.vision.triangulate.Placement
    ended: bool = False                   # the person said "done eating": no more bites
    interrupted: tuple | None = None      # (place, moves left): the step a pause left

    def new_meal(self) -> None:
        """Begin the meal again (the page's Start meal after a finished one): no bite yet."""
        self.bites_delivered, self.bite_times, self.ended = 0, [], False

    def __post_init__(self):
        self.arm = self.arm or default_arm()
        if self.perception is None:
            # ground truth never decides by default: the runner names what the actions see
            # (CameraPerception on pixels, or the simulated sensor chosen for a simulation)
            raise TypeError("Meal: perception is required (robobk.vision.perception."
                            "CameraPerception, or robobk.sim.perception.SimulatedPerception "
                            "chosen explicitly for a simulation)")
        if self.spoon_reach_m is None:
            self.spoon_reach_m = spoon_bowl_reach(self.scenario, self.arm)

    @property
    def finished(self) -> bool:
        return self.ended or self.bites_delivered >= self.bites

    @property
    def scale(self) -> float:
        return self.scenario.feeding.speed_scale

    def govern(self, traj: JointTrajectory, samples: int = 400,
               everywhere: bool = False) -> JointTrajectory:
        """Slow ``traj`` down where the spoon passes near the face.

        Wherever the spoon comes within ``near_face_m`` (+ the margin for the
        head's sway, + ``spoon_reach_m``: the bowl's edge leads its centre) of the mouth, time is stretched locally so the spoon's
        speed stays under ``near_face_speed_mps``; the stretch ramps in and out
        smoothly (a sliding maximum, then a Hann window), the path is unchanged.
        With ``everywhere`` the whole move is held under that speed, wherever the mouth
        is believed to be: the approach (X5) heads for a face the camera placed, and a
        face placed wrong (a false one, a wrong distance) must not let the spoon pass the
        real one fast.
        """
        p = self.params
        if traj.duration <= 0:
            return traj
        if self.mouth is None:
            from ..config.scenario import mouth_position
            self.mouth = mouth_position(self.scenario)
        t = np.linspace(traj.times[0], traj.times[-1], samples)
        q, qd = traj.sample(t)
        pos = spoon_position(q, self.arm)
        speed = np.linalg.norm(np.gradient(pos, t, axis=0), axis=1)
        # the spoon centre is governed wherever any point of the bowl may be near the face
        near = (np.ones(samples, dtype=bool) if everywhere else
                np.linalg.norm(pos - self.mouth, axis=1)
                < p.near_face_m + p.near_face_margin_m + self.spoon_reach_m)
        f = np.ones(samples)
        f[near] = np.maximum(1.0, speed[near] / p.near_face_speed_mps)
        if f.max() <= 1.0:
            return traj
        w = 31
        padded = np.pad(f, w // 2, mode="edge")
        fmax = np.lib.stride_tricks.sliding_window_view(padded, w).max(axis=1)
        kernel = np.hanning(w + 2)[1:-1]
        kernel /= kernel.sum()
        f = np.maximum(f, np.convolve(np.pad(fmax, w // 2, mode="edge"), kernel, mode="valid"))
        dt = np.diff(t) * 0.5 * (f[:-1] + f[1:])
        t_new = t[0] + np.concatenate([[0.0], np.cumsum(dt)])
        return JointTrajectory(t_new, q, qd / f[:, None])


def _q(ctx):
    return np.array(ctx.plant.joint_state().q, dtype=float)


def resumed(ctx) -> bool:
    """Whether the place was entered by a resume: a transition out of the hold place (the
    place bound to ``hold_for_confirmation``, X9) back to this place, which the net enables
    only for the place the pause came from (its memory ``from_X*``)."""
    sup = ctx.supervisor
    if ctx.via is None:
        return False
    holds = {p for p, a in sup.bindings.items() if a == "hold_for_confirmation"}
    return any(p in holds for p, _ in sup.net.transition(ctx.via).inputs)


class _Moves(Action):
    """Run a list of trajectory builders one after the other; ``done(ctx)`` at the end."""

    def __init__(self, meal: Meal):
        self.meal = meal
        self._mid = None
        self._current = None
        self._queue = []

    def plan(self, ctx) -> list:
        return []

    def done(self, ctx) -> None:
        pass

    def start(self, ctx):
        left = self.meal.interrupted
        self.meal.interrupted = None
        if left is not None and left[0] == ctx.place and resumed(ctx):
            self._queue = list(self.resume_plan(ctx, left[1]))
        else:
            self._queue = list(self.plan(ctx))
        self._next(ctx)

    def resume_plan(self, ctx, left: list) -> list:
        """The moves that finish the step a pause interrupted, from where the arm stands:
        the builders left (the interrupted one first, rebuilt from the arm's joints).  An
        action whose moves are not builders of the arm's joints overrides this."""
        return left

    def _next(self, ctx):
        if not self._queue:
            self._mid = None
            self._current = None
            self.done(ctx)
            return
        build = self._queue.pop(0)
        self._current = build
        traj = build(_q(ctx)) if callable(build) else build
        self._mid = ctx.plant.move(traj, tag=f"{ctx.place}:{ctx.action_name}")

    def on_plant_event(self, ctx, ev):
        if self._mid is None or ev.data.get("move_id") != self._mid:
            return
        if ev.name == "move_done":
            self._next(ctx)
        elif ev.name in ("move_rejected",):
            self._mid = None

    def cancel(self, ctx):
        # what is left of the step, for a Resume that comes back to this place (start)
        left = ([self._current] if self._mid is not None and self._current is not None else [])
        self.meal.interrupted = (ctx.place, left + list(self._queue))
        if self._mid is not None:
            ctx.plant.stop()
            self._mid = None

    @property
    def moving(self) -> bool:
        return self._mid is not None

    def to_pose(self, name):
        meal = self.meal
        return lambda q: meal.govern(trapezoid(q, meal.poses[name], meal.arm, meal.scale))

    def to_joints(self, target):
        meal = self.meal
        return lambda q: meal.govern(trapezoid(q, target, meal.arm, meal.scale))

    def route(self, name):
        """To pose ``name`` directly or through the waypoint ``via_deg``, whichever is quicker.

        Both routes are governed near the face; the direct joint path from the bowl to
        the face passes close to the mouth and would be slowed most of its way.
        """
        meal = self.meal
        target = meal.poses[name]
        via = np.radians(meal.params.via_deg)

        def build(q):
            direct = meal.govern(trapezoid(q, target, meal.arm, meal.scale))
            a = meal.govern(trapezoid(q, via, meal.arm, meal.scale))
            b = meal.govern(trapezoid(via, target, meal.arm, meal.scale))
            return direct if direct.duration <= a.duration + b.duration else a.then(b)

        return build


class Park(_Moves):
    def start(self, ctx):
        ctx.plant.enable_drives()
        super().start(ctx)

    def plan(self, ctx):
        return [self.to_pose("home")]


def _look_pose(meal):
    return "look_at_bowl" if "look_at_bowl" in meal.poses else "ready_to_pick"


class SearchFood(_Moves):
    def plan(self, ctx):
        self._looking = False
        return [self.route(_look_pose(self.meal))]

    def done(self, ctx):
        self._looking = True

    def tick(self, ctx):
        if not getattr(self, "_looking", False):
            return
        food = self.meal.perception.food(ctx.plant.camera_frame(), _q(ctx))
        if food is not None:
            self._looking = False
            ctx.emit("food_located")


class MoveToBowl(_Moves):
    def plan(self, ctx):
        meal = self.meal
        pick = meal.params.picks[meal.scoops % len(meal.params.picks)]
        over = meal.poses["ready_to_pick"]
        if np.max(np.abs(_q(ctx) - over)) > 1e-3:
            return [self.to_pose("ready_to_pick"), self.to_pose(pick)]   # from above, not through the rim
        return [self.to_pose(pick)]

    def done(self, ctx):
        ctx.emit("u2")


class Scoop(_Moves):
    _tries = 0
    _weigh = None

    def plan(self, ctx):
        self._tries = 0
        self._weigh = None
        return self._scoop()

    def _scoop(self):
        meal = self.meal
        p = meal.params

        goal_q = []                     # fixed at the first build: a resumed drag ends there too

        def drag(q):
            if not goal_q:
                pos = spoon_position(q, meal.arm)
                rp = meal.poses["ready_to_pick"]
                goal = spoon_position(rp, meal.arm)
                d = goal[:2] - pos[:2]
                n = np.linalg.norm(d)
                step = d / n * p.scoop_drag_mm / 1000.0 if n > 1e-6 else np.zeros(2)
                target = np.array([pos[0] + step[0], pos[1] + step[1],
                                   pos[2] + p.scoop_lift_mm / 1000.0])
                goal_q.append(inverse(target, 0.0, meal.scenario.feeding.elbow, meal.arm))
            return trapezoid(q, goal_q[0], meal.arm, meal.scale * 0.5)

        return [drag, self.to_pose("ready_to_pick")]

    def done(self, ctx):
        read = cell_of(ctx.plant)
        if read is not None:          # weigh the spoon (tick), then decide
            self._weigh = Weigh(read, self.meal.params.load.samples)
            return
        # without a load cell only a sensor that can tell (the simulated one) says the spoon
        # came up empty; the camera does not see the spoon, so on it a scoop counts as loaded
        sensed = getattr(self.meal.perception, "spoon_loaded", None)
        loaded = None if sensed is None else sensed(ctx.plant.camera_frame())
        self._decide(ctx, loaded)

    def tick(self, ctx):
        w = getattr(self, "_weigh", None)
        if w is None or self.moving:
            return
        g = w.step()
        if g is None:                 # not enough samples yet, or a dead cell (its fault: u8)
            return
        self._weigh = None
        self._decide(ctx, g >= self.meal.params.load.portion_min_g, load_g=round(g, 2))

    def _decide(self, ctx, loaded, **why):
        if why:
            why["by"] = "load"
        if loaded is False and self._tries < self.meal.params.scoop_retries:
            self._tries += 1
            self.meal.scoops += 1
            pick = self.meal.params.picks[self.meal.scoops % len(self.meal.params.picks)]
            self._queue = [self.to_pose(pick)] + self._scoop()
            self._next(ctx)
            return
        if loaded is False:
            ctx.emit("u10", reason="nothing on the spoon", **why)
            return
        self.meal.scoops += 1
        ctx.emit("u3", **why)


class SearchFace(_Moves):
    """The seed's sweep while no face is seen, its IBVS once one is (:class:`robobk.vision.servo.IBVS`)."""

    def resume_plan(self, ctx, left):
        return self.plan(ctx)           # the search starts again: the face may have moved

    def plan(self, ctx):
        from ..vision.servo import FaceSearch

        self._search = FaceSearch(self.meal.params, self.meal.poses["detect"],
                                  self.meal.arm.lower, self.meal.arm.upper,
                                  getattr(self.meal.perception, "camera", None), self.meal.arm)
        self._ibvs = False
        self._next_t = 0.0
        self._parallax = None
        return [self.route("detect")]

    def done(self, ctx):
        moved = getattr(self.meal.perception, "moved", None)
        if moved is not None:
            moved()                              # the face is where the camera now looks
        if self._parallax is not None:
            self._parallax["after"] = _frame_time(ctx)   # a view from a frame newer than this
            return
        self._ibvs = True
        self._search.arrived(ctx.now())          # the sweep's dwell counts from the arrival

    def tick(self, ctx):
        if self._parallax is not None:
            self._parallax_tick(ctx)
            return
        if not self._ibvs or self.moving or ctx.now() < self._next_t:
            return
        now = ctx.now()
        self._next_t = now + self.meal.params.ibvs_period_s
        q = _q(ctx)
        det = self.meal.perception.face(ctx.plant.camera_frame(), q)
        if _target_alarm(self.meal, ctx):
            return
        target = self._search.step(q, None if det is None else det.offset_px, now,
                                   None if det is None else det.position_W)
        if det is not None and self._search.located and det.position_W is not None:
            self.meal.face = det
            self.meal.mouth = np.asarray(det.position_W, dtype=float)   # the governor's too
            self._ibvs = False
            if getattr(self.meal.perception, "view", None) is not None:
                self._start_parallax(ctx, q, det)      # the mouth placed from several views
                return
            ctx.emit("u4", offset_px=list(det.offset_px),      # other faces: reported only
                     other_faces=len(getattr(self.meal.perception, "other_faces", None) or ()))
            return
        if target is not None:   # a sweep angle, or an IBVS step (none when centred: the
            self._queue = [self.to_joints(target)]       # arm does not chase the head's sway)
            self._next(ctx)


    # -- the mouth placed from the arm's own motion (robobk.vision.triangulate) -------------
    def _start_parallax(self, ctx, q, det):
        """Views of the mouth from the centred pose, with joint 1 turned + and − parallax_deg
        (the camera moves sideways by the arm's known motion) and back at the centred pose;
        then :meth:`_placed`."""
        from ..vision.triangulate import MouthPlacer

        p = self.meal.params.placement
        d = math.radians(p.parallax_deg)
        stops = []
        for s in (1.0, -1.0, 0.0):          # and back: a fourth view, the approach's start pose
            t = np.array(q, float)
            t[0] += s * d
            stops.append(np.clip(t, self.meal.arm.lower, self.meal.arm.upper))
        tries = 0 if self._parallax is None else self._parallax["tries"] + 1
        self._parallax = {"placer": MouthPlacer(self.meal.perception.camera, p), "det": det,
                          "stops": stops, "after": _frame_time(ctx), "misses": 0, "tries": tries}

    def _parallax_tick(self, ctx):
        px = self._parallax
        if self.moving or px["after"] is None:
            return
        frame = ctx.plant.camera_frame()
        if frame is None or frame.time <= px["after"]:
            return                                   # a frame from before the arm stopped, or seen
        px["after"] = frame.time
        q = _q(ctx)
        view = self.meal.perception.view(frame, q, self.meal.mouth)
        if view is None:
            px["misses"] += 1
            if px["misses"] < self.meal.params.approach_lost_checks:
                return
        else:
            px["placer"].add(*view)
        px["misses"], px["after"] = 0, None
        if px["stops"]:
            self._queue = [self.to_joints(px["stops"].pop(0))]
            self._next(ctx)
            return
        self._placed(ctx)

    def _placed(self, ctx):
        meal, px = self.meal, self._parallax
        f = meal.scenario.feeding
        out = px["placer"].place(f.approach_direction, meal.params.placement_error_mm / 1000.0)
        meal.placement = out
        if not out.ok and px["tries"] < meal.params.placement.retries:
            self._start_parallax(ctx, _q(ctx), px["det"])     # once more (the head moved?)
            return
        self._parallax = None
        if not out.ok:
            # the bound cannot be met: the approach does not start
            ctx.emit("u10", reason=f"mouth not placed within feeding.placement_error_mm: {out.reason}",
                     placement=out.to_dict())
            return
        from dataclasses import replace as _replace

        meal.face = _replace(px["det"], position_W=tuple(float(x) for x in out.point))
        meal.mouth = np.asarray(out.point, dtype=float)
        ctx.emit("u4", offset_px=list(px["det"].offset_px), placement=out.to_dict(),
                 other_faces=len(getattr(meal.perception, "other_faces", None) or ()))


def _target_alarm(meal, ctx, action=None) -> bool:
    """The person's face lost with another face in view (robobk.vision.target): stop and
    pause (u10) with the reason; the arm never switches to the other face."""
    alarm = getattr(meal.perception, "target_alarm", None)
    if not alarm:
        return False
    meal.faces_lost += 1
    if action is not None:
        action.cancel(ctx)
    ctx.emit("u10", reason=alarm)
    return True


def _frame_time(ctx) -> float:
    """The time of the camera's latest frame (the camera's own clock: a view is taken from a
    newer frame than the one there when the arm stopped); -inf when there is none."""
    frame = ctx.plant.camera_frame()
    return -math.inf if frame is None else float(frame.time)


def _feed_points(meal):
    f = meal.scenario.feeding
    u = np.asarray(f.approach_direction, dtype=float)
    u = u / np.linalg.norm(u)
    mouth = np.asarray(meal.face.position_W, dtype=float)
    feed = mouth + u * f.stand_off_mm / 1000.0
    return feed + u * f.approach_mm / 1000.0, feed


class ApproachMouth(_Moves):
    def plan(self, ctx):
        meal = self.meal
        f = meal.scenario.feeding
        start, feed = _feed_points(meal)
        pitch = math.radians(f.pitch_deg)
        q_start = inverse(start, pitch, f.elbow, meal.arm)
        line = cartesian_line(start, feed, pitch, f.elbow, meal.arm, meal.scale,
                              v_lin=f.linear_speed_mm_s / 1000.0,
                              a_lin=f.linear_accel_mm_s2 / 1000.0)
        # both moves of the approach run under the near-face speed over their whole length,
        # not only near the mouth the camera placed: the pixel campaign found false faces
        # placed 30 mm deeper than the real one, and the move to the approach's start then
        # passed the real mouth at 0.063 m/s (P12 allows 0.05 within 0.1 m)
        self._misses, self._next_t, self._lost = 0, 0.0, False
        return [lambda q: meal.govern(trapezoid(q, q_start, meal.arm, meal.scale), everywhere=True),
                meal.govern(line, everywhere=True)]

    def resume_plan(self, ctx, left):
        """Paused before the line: to its start, then the line; on the line (a trajectory
        from the line's start): the rest of it, from where the spoon stands."""
        self._misses, self._next_t, self._lost = 0, 0.0, False
        if len(left) != 1 or callable(left[0]):
            return left
        meal = self.meal
        f = meal.scenario.feeding
        feed = _feed_points(meal)[1]
        pos = spoon_position(_q(ctx), meal.arm)
        if np.linalg.norm(feed - pos) < 1e-4:
            return []
        line = cartesian_line(pos, feed, math.radians(f.pitch_deg), f.elbow, meal.arm, meal.scale,
                              v_lin=f.linear_speed_mm_s / 1000.0, a_lin=f.linear_accel_mm_s2 / 1000.0)
        return [meal.govern(line, everywhere=True)]

    def tick(self, ctx):
        """Watch the face while the camera should see it; lost → stop and pause (u10)."""
        meal, now = self.meal, ctx.now()
        if not self.moving or self._lost or now < self._next_t or meal.face is None:
            return
        self._next_t = now + meal.params.ibvs_period_s
        q = _q(ctx)
        expects = getattr(meal.perception, "expects_face", None)
        if expects is None or not expects(q, meal.face.position_W):
            self._misses = 0
            return
        if meal.perception.face(ctx.plant.camera_frame(), q) is not None:
            self._misses = 0
            return
        if _target_alarm(meal, ctx, self):
            self._lost = True
            return
        self._misses += 1
        if self._misses >= meal.params.approach_lost_checks:
            self._lost = True
            meal.faces_lost += 1
            self.cancel(ctx)
            ctx.emit("u10", reason="face lost during the approach")

    def done(self, ctx):
        ctx.emit("u5")


class Retract(_Moves):
    def plan(self, ctx):
        meal = self.meal
        f = meal.scenario.feeding
        pos = spoon_position(_q(ctx), meal.arm)
        start = _feed_points(meal)[0] if meal.face is not None else pos
        if np.linalg.norm(start - pos) < 1e-4:
            return []
        return [meal.govern(cartesian_line(pos, start, math.radians(f.pitch_deg), f.elbow, meal.arm,
                                           meal.scale, v_lin=f.linear_speed_mm_s / 1000.0,
                                           a_lin=f.linear_accel_mm_s2 / 1000.0))]

    def done(self, ctx):
        ctx.emit("u10" if self.meal.finished else "u7")


class EmergencyStop(Action):
    def start(self, ctx):
        ctx.plant.estop()
        ctx.plant.disable_drives()


class HoldForConfirmation(Action):
    def start(self, ctx):
        ctx.plant.stop()


class WaitForPerson(_Moves):
    """Look at the bowl until food is seen, then at the person until the face is back."""

    def plan(self, ctx):
        self._since = None
        self._looking = None
        return [self.route(_look_pose(self.meal))]

    def done(self, ctx):
        self._looking = "food" if self._looking is None else "face"

    def tick(self, ctx):
        if self._looking is None or self.moving:
            return
        frame, q = ctx.plant.camera_frame(), _q(ctx)
        if self._looking == "food":
            if self.meal.perception.food(frame, q) is not None:
                self._looking = "moving"
                self._queue = [self.route("detect")]
                self._next(ctx)
            return
        if self._looking != "face":
            return
        ok = self.meal.perception.face(frame, q) is not None
        if not ok:
            self._since = None
            return
        if self._since is None:
            self._since = ctx.now()
        if ctx.now() - self._since >= self.meal.params.person_back_s:
            self._looking = "done"
            ctx.emit("u7")


def feeding_actions(meal: Meal) -> dict:
    """Action name → factory, for :class:`~robobk.supervisor.Supervisor`."""
    classes = {
        "park": Park, "search_food": SearchFood, "move_to_bowl": MoveToBowl, "scoop": Scoop,
        "search_face": SearchFace, "approach_mouth": ApproachMouth, "hold_for_bite": HoldForBite,
        "retract": Retract, "emergency_stop": EmergencyStop,
        "hold_for_confirmation": HoldForConfirmation, "wait_for_person": WaitForPerson,
    }
    out = {}
    for name, cls in classes.items():
        if cls in (EmergencyStop, HoldForConfirmation):
            out[name] = cls
        else:
            out[name] = (lambda c: (lambda: c(meal)))(cls)
    return out


def load_feeding_params(path=None) -> FeedingParams:
    """The ``feeding`` section of ``models/supervisor.yaml`` (or ``path``)."""
    from ..config.schema import load_dataclass
    from ..supervisor.config import SUPERVISOR_FILE

    return load_dataclass(FeedingParams, path or SUPERVISOR_FILE, ("feeding",))
