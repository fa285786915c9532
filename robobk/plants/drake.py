"""``DrakePlant``: the arm, the scene and the person simulated with Drake.

The diagram and the plant's options are :mod:`robobk.plants.drake_diagram`'s
(:func:`build_diagram`: plant, scene, camera, Meshcat, in one straight sequence).

Drive model
    Steppers are position devices: while a joint keeps up it *is* where the
    step train puts it.  The plant therefore moves each joint along its
    trapezoidal trajectory exactly (no PD loop to tune), and at every step
    asks Drake's inverse dynamics what torque that motion needs (inertia,
    Coriolis, gravity, the food on the spoon, a person pushing).  A joint
    whose motor cannot deliver it (holding torque × reduction × η) **stalls**:
    it stops following (missed steps) and the plant raises ``stall`` — while
    moving or holding still, whenever the drives are on.
    Unpowered drives hold by the drive train's friction (assumed).
Checks at every step
    Joint limits (``limit`` event, the move stops), collisions between
    unfiltered geometries (SceneGraph ``HasCollisions``, every contact, even
    faces that only touch; the food is visual only, so the spoon may dip into
    it), and the runtime safety properties P10–P13 (:mod:`robobk.safety`; P12
    on the spoon bowl's point nearest the mouth, from its collision box), told
    the supervisor's place through
    :meth:`DrakePlant.observe_place`; the first breach of each raises
    ``safety_violation`` (which the supervisor maps to u8).
The spoon's load cell
    :meth:`DrakePlant.load_reading` is what the cell under the spoon mount reads
    (:class:`robobk.plants.loadcell.SimulatedCell`): the food's weight while the spoon is
    loaded, less the push of a contact — the spoon bowl's penetration into another body,
    from SceneGraph's contact results, times ISO/TS 15066's face stiffness.  As the
    firmware does, a force beyond ``safety.contact_limit_n`` halts the arm, turns the drives
    off and raises ``fault`` (code ``CONTACT``).
Time
    Simulated; :meth:`advance` integrates as fast as the machine allows.
"""

from __future__ import annotations

import math

import numpy as np

from ..kinematics import default_arm, spoon_pitch, spoon_position
from ..sim.person import PersonScript, PersonState
from ..safety import SafetyLimits, SafetyMonitor, Sample, load_safety_limits
from .base import CameraFrame, PlantEvent, SimulatedDrives
from .drake_diagram import FAR_CLIP_M, DrakePlantOptions, build_diagram, collision_pairs
from .loadcell import CellOfTheSpoon, SimulatedCell

__all__ = ["DrakePlant", "DrakePlantOptions", "build_diagram"]

#: the face textures' mouth-open ratio (closed, open) as the face mesh reads them frontally
TEXTURE_RATIO = {False: 0.075, True: 0.21}

#: the caregiver's mouth (her face quad's origin) from her head's centre (models/scene/caregiver.sdf)
CAREGIVER_MOUTH = np.array([-0.0866, 0.0, -0.02])

# where the plant parks what must not be seen (the face not showing, the food of an empty bowl):
# far below the table, beyond the camera's far clipping plane, so the renderer culls it
_PARKED_W = np.array([0.0, 0.0, -10 * FAR_CLIP_M])


def _hermite(m, tau):
    """Cubic Hermite sample of a move's knots at ``tau`` (knot pointer kept in ``m["k"]``)."""
    T, Q, QD = m["T"], m["Q"], m["QD"]
    n = T.shape[0]
    if n == 1 or tau <= 0.0:
        return Q[0].copy(), np.zeros(4) if n == 1 else QD[0].copy()
    if tau >= T[-1]:
        return Q[-1].copy(), np.zeros(4)
    k = m["k"]
    while k < n - 2 and T[k + 1] <= tau:
        k += 1
    m["k"] = k
    h = T[k + 1] - T[k]
    s = (tau - T[k]) / h
    s2, s3 = s * s, s * s * s
    p0, p1, m0, m1 = Q[k], Q[k + 1], QD[k] * h, QD[k + 1] * h
    q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1
    qd = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1
          + (3 * s2 - 2 * s) * m1) / h
    return q, qd


class DrakePlant(CellOfTheSpoon, SimulatedDrives):
    """A :class:`~robobk.plants.Plant` simulated with Drake (see the module notes)."""

    n_joints = 4

    def __init__(self, scenario=None, person: PersonScript | None = None,
                 options: DrakePlantOptions | None = None, arm=None,
                 limits: SafetyLimits | None = None, meshcat=None, q0=None):
        from pydrake.math import RigidTransform
        from pydrake.multibody.tree import MultibodyForces

        from ..config.scenario import default_scenario, scene_frames

        self.scenario = scenario or default_scenario()
        self.options = options or DrakePlantOptions()
        self.arm = arm or default_arm()
        self.meshcat = meshcat
        parts = build_diagram(self.scenario, self.options, meshcat)
        self.__dict__.update({k: v for k, v in parts.items()})
        self._RigidTransform = RigidTransform
        from pydrake.math import RotationMatrix
        self._RotationMatrix = RotationMatrix
        self.context = self.diagram.CreateDefaultContext()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.sg_context = self.scene_graph.GetMyContextFromRoot(self.context)
        self.sensor_context = (None if self.sensor is None
                               else self.sensor.GetMyContextFromRoot(self.context))
        self.robot = self.plant.GetModelInstanceByName("robobk")
        self.person_body = self.plant.GetBodyByName("person")
        self.face_bodies = {k: self.plant.GetBodyByName(f"face_{k}") for k in ("closed", "open")}
        self.food_body = self.plant.GetBodyByName("food")
        self.caregiver_body = self.plant.GetBodyByName("caregiver")
        self.tool_body = self.plant.GetBodyByName(self.arm.tool_frame)
        self._tool_frame_id = self.plant.GetBodyFrameIdOrThrow(self.tool_body.index())
        self._forces = MultibodyForces(self.plant)
        self._v_idx = np.array([self.plant.GetJointByName(n).velocity_start() for n in self.arm.urdf_joints])
        self._q_idx = [self.plant.GetJointByName(n).position_start() for n in self.arm.urdf_joints]
        frames = scene_frames(self.scenario)
        self._mouth_W0 = frames[self.scenario.frames.mouth][:3, 3]
        self.bowl_W = frames[self.scenario.frames.bowl][:3, 3]
        self.bowl_origin_W = frames["bowl::bowl"][:3, 3] if "bowl::bowl" in frames else \
            self.bowl_W - np.array([0.0, 0.0, 0.02])
        self._limits = limits or load_safety_limits()
        # P12's mouth: the simulated person's, unless a callable gives another (the twin of a
        # real arm judges the spoon against the mouth the detectors placed)
        self.mouth_source = None
        self._bowl_boxes = self._spoon_bowl_boxes()
        self._head_r = self._head_radius()
        if meshcat is not None:
            # look at the arm, the bowl and the person from the side
            meshcat.SetCameraPose(np.array([0.35, -0.95, 0.55]), np.array([0.15, 0.0, 0.18]))
        self.reset(q0, person)

    def reset(self, q0=None, person: PersonScript | None = None, camera: bool | None = None,
              limits: SafetyLimits | None = None) -> None:
        """Start afresh at ``q0`` (time 0, drives on, nothing loaded) without rebuilding Drake.

        ``person`` replaces the person script (default: keep it); ``camera``
        switches rendering and ``limits`` the safety thresholds (default: keep them).
        """
        if limits is not None:
            self._limits = limits
        script = person if person is not None else getattr(self, "person", None)
        script = script.script if isinstance(script, PersonState) else (script or PersonScript())
        self.person = PersonState(script, self.person_xyz, self._mouth_W0 - self.person_xyz,
                                  rng=self.options.seed)
        self.monitor = SafetyMonitor(self._limits, self.arm.lower, self.arm.upper,
                                     self.arm.torque_capacity)
        self.t = 0.0
        self.q = np.array(q0 if q0 is not None else np.zeros(4), dtype=float)
        self.qd = np.zeros(4)
        self._drives = True
        self._move = None            # dict(traj, t0, id, tag, knots)
        self._move_seq = 0
        self._stopping = False
        self._stalled = np.zeros(4, dtype=bool)
        self._events: list[PlantEvent] = []
        self._in_collision = False
        self._contacts = set()
        self._torque_key = None
        self._nominal = np.zeros(4)
        self._last_check_q = None
        self._last_check_head = None
        self.spoon_loaded = False
        self._in_food = False
        self.cell = SimulatedCell()
        self.contact_n = 0.0          # the spoon's contact force (penetration x stiffness)
        self._contact_latched = False
        self._cell_reported = False
        self.empty_scoops = 0         # campaign faults: the next scoops pick up nothing ...
        self.drop_food = False        # ... the food falls off the moving spoon
        if not hasattr(self, "cell_halts"):
            self.cell_halts = True    # False for the twin of the firmware, which halts itself
        self.portions = self.options.portions
        self._spoon = spoon_position(self.q, self.arm)
        self.spoon_speed = 0.0
        self._bowl_prev = None       # world poses (R, p) of the bowl boxes at the last step
        self.bowl_near_W = self._spoon.copy()
        self.bowl_speed = 0.0
        self.torque = np.zeros(4)
        self._next_frame_t = 0.0
        self._frame_due = True
        self._next_viz_t = 0.0
        if camera is not None:
            self.set_camera(camera)
        elif not hasattr(self, "camera_on"):
            self.set_camera(self.options.camera)
        self.trace = []              # (t, q1..q4, spoon speed, distance to mouth) every 10th step
        self._n = 0
        self._apply_positions()
        self._frame = CameraFrame(self.t, None, self._truth())
        self._frame_due = True
        if self.viz is not None:
            self.diagram.ForcedPublish(self.context)

    # ------------------------------------------------------------------ protocol
    def now(self) -> float:
        return self.t

    def advance(self, dt: float) -> None:
        h = self.options.step_s
        n = max(1, int(round(dt / h)))
        for _ in range(n):
            self._step(h)

    def move(self, trajectory, *, tag=None) -> int:
        self._move_seq += 1
        mid = self._move_seq
        if not self._drives:
            self._emit("move_rejected", move_id=mid, tag=tag, reason="drives disabled")
            return mid
        if self._move is not None:
            self._emit("move_cancelled", move_id=self._move["id"], tag=self._move["tag"])
        self._stalled[:] = False
        self._stopping = False
        start = np.asarray(trajectory.start)
        if np.max(np.abs(start - self.q)) > 1e-3:
            from ..motion import trapezoid
            trajectory = trapezoid(self.q, start, self.arm).then(trajectory)
        self._move = dict(traj=trajectory, t0=self.t, id=mid, tag=tag, k=0,
                          T=trajectory.times - trajectory.times[0], Q=trajectory.q, QD=trajectory.qd,
                          duration=trajectory.duration)
        return mid

    def stop(self) -> None:
        if self._move is not None:
            self._stopping = True

    def camera_frame(self):
        """The latest frame; its image is rendered now if a new one is due (at most
        ``camera_rate_hz``), so nothing is rendered while nobody looks."""
        if self._frame_due and self.camera_on:
            self._frame_due = False
            self._frame = self._capture()
        return self._frame

    def snapshot(self) -> dict:
        return {"t": round(self.t, 6), "q": [round(float(x), 6) for x in self.q],
                "drives": self._drives, "moving": self._move is not None,
                "spoon_loaded": self.spoon_loaded, "portions": self.portions}

    def close(self) -> None:
        pass

    # ------------------------------------------------------------------ extras
    def observe_place(self, place: str) -> None:
        """Tell the person (who sees the status display) and the safety monitor the place."""
        self.person.observe_place(place)
        self.monitor.place = place

    def set_camera(self, on: bool) -> None:
        if on and self.sensor is None:
            from ..errors import RobobkError
            raise RobobkError("this Drake plant was built without a renderer "
                              "(DrakePlantOptions(render=False)): it cannot render the camera")
        self.camera_on = bool(on)

    def refresh_scene(self) -> None:
        """Re-pose the scene (arm, person, face, food) at the present time and make the next
        :meth:`camera_frame` render anew: for a caller that changed the person or the joints
        by hand (a recording, a benchmark)."""
        self._apply_positions()
        self._frame_due = True

    @property
    def mouth_W(self) -> np.ndarray:
        return self.person.mouth(self.t)

    @property
    def spoon_W(self) -> np.ndarray:
        return self._spoon.copy()

    # ------------------------------------------------------------------ internals
    def _halt(self, why):
        if self._move is not None:
            self._emit("move_stopped", move_id=self._move["id"], tag=self._move["tag"], reason=why)
        self._move = None
        self._stopping = False
        self.qd = np.zeros(4)

    def _apply_positions(self):
        q_u = self.arm.to_urdf(self.q)
        x = self.plant.GetPositions(self.plant_context)
        for i, j in enumerate(self._q_idx):
            x[j] = q_u[i]
        self.plant.SetPositions(self.plant_context, x)
        head = self.person.head_position(self.t)
        self._head = head
        X = self._RigidTransform
        self.plant.SetFreeBodyPose(self.plant_context, self.person_body, X(head))
        if self.sensor is None and self.viz is None:
            return              # the face photographs and the food are seen, never touched
        # the face showing sits on the mouth; the other (both when looking away) is parked
        # beyond the camera's far clipping plane, where the renderer culls it unrendered
        front = self.person.mouth_offset + np.array([-0.004, 0.0, 0.0])
        show = ("open" if self.person.mouth_open else "closed") if self.person.face_visible else None
        yaw = self.person.head_yaw(self.t)          # a head turn (turn_head) turns the face
        if yaw:
            R = self._RotationMatrix.MakeZRotation(yaw)
            face = self._RigidTransform(R, head + R.matrix() @ front)
        else:
            face = X(head + front)
        for k, body in self.face_bodies.items():
            pose = face if k == show else X(_PARKED_W)
            self.plant.SetFreeBodyPose(self.plant_context, body, pose)
        carer = self.person.caregiver_head(self.t)
        self.plant.SetFreeBodyPose(self.plant_context, self.caregiver_body,
                                   X(_PARKED_W if carer is None else carer))
        # the food's top goes down from the full surface to the bowl's bottom, portion by portion
        full = self.options.portions
        if self.portions > 0:
            top = self.bowl_origin_W[2] + 0.005 + 0.015 * self.portions / max(full, 1)
        else:
            top = None                                  # empty: parked out of sight
        self.plant.SetFreeBodyPose(self.plant_context, self.food_body,
                                   X(_PARKED_W if top is None else
                                     np.array([self.bowl_W[0], self.bowl_W[1], top])))

    def _step(self, h):
        t_new = self.t + h
        q_old, qd_old = self.q, self.qd
        q_new, qd_new = q_old.copy(), np.zeros(4)
        done = False
        if self._move is not None and self._drives:
            m = self._move
            if self._stopping:
                a = self.arm.a_max
                v = np.sign(qd_old) * np.maximum(np.abs(qd_old) - a * h, 0.0)
                q_new = q_old + 0.5 * (qd_old + v) * h
                qd_new = v
                if not np.any(v):
                    self._emit("move_stopped", move_id=m["id"], tag=m["tag"], reason="stop")
                    self._move, self._stopping = None, False
            else:
                tau = t_new - m["t0"]
                qc, qdc = _hermite(m, tau)
                if self._stalled.any():
                    qc = np.where(self._stalled, q_old, qc)
                    qdc = np.where(self._stalled, 0.0, qdc)
                q_new, qd_new = qc, qdc
                done = tau >= m["duration"] - 1e-12
        qdd = (qd_new - qd_old) / h
        # torque the motion needs (and what a person's push adds)
        self.q, self.qd, self.t = q_new, qd_new, t_new
        self._apply_positions()
        key = (q_new.tobytes(), qd_new.tobytes(), qdd.tobytes(), self.spoon_loaded)
        if key != self._torque_key:
            self._torque_key = key
            self._nominal = self._torques(qd_new, qdd)
        nominal = self._nominal
        motor = nominal
        ov = self.person.overload
        if ov is not None:
            motor = nominal.copy()
            motor[ov[0]] += ov[1]
        self.torque = nominal
        if self._drives:
            # a powered stepper must deliver the torque whether it moves or holds still:
            # a person pushing a halted arm harder than the holding torque slips it too
            over = (np.abs(motor) > self.arm.torque_capacity) & ~self._stalled
            if over.any():
                for j in np.flatnonzero(over):
                    self._emit("stall", joint=f"J{j + 1}", required_Nm=round(float(abs(motor[j])), 4),
                               capacity_Nm=round(float(self.arm.torque_capacity[j]), 4),
                               moving=self._move is not None)
                self._stalled |= over
                self.q = np.where(over, q_old, self.q)
                self.qd = np.where(over, 0.0, self.qd)
                self._apply_positions()
        # joint limits (the safety monitor sees the commanded angle, before the stop at the limit)
        q_cmd = self.q
        if np.any(self.q < self.arm.lower) or np.any(self.q > self.arm.upper):
            j = int(np.argmax((self.q < self.arm.lower) | (self.q > self.arm.upper)))
            self._emit("limit", joint=f"J{j + 1}", q=float(self.q[j]))
            self.q = np.clip(self.q, self.arm.lower, self.arm.upper)
            self._halt("limit")
            self._apply_positions()
        if done and self._move is not None:
            m = self._move
            self._move = None
            self._emit("move_done", move_id=m["id"], tag=m["tag"], stalled=bool(self._stalled.any()))
        # collisions
        # (a still arm next to a head that swayed less than 1 mm cannot start touching anything)
        head = self._head
        if (self._last_check_q is None or np.any(self.q != self._last_check_q)
                or self.person.lunging or np.max(np.abs(head - self._last_check_head)) > 1e-3):
            self._last_check_q, self._last_check_head = self.q.copy(), head
            qo = self.scene_graph.get_query_output_port().Eval(self.sg_context)
            hit = qo.HasCollisions()
        else:
            qo, hit = None, self._in_collision
        if hit and qo is not None:
            # every contact SceneGraph reports is a collision, whether or not a pair can be
            # named (faces that just touch have no penetration pair); a contact that persists
            # is reported once, and a new pair while it persists is reported again
            pairs = collision_pairs(qo)
            new = [p for p in pairs if p not in self._contacts]
            if new:
                self._emit("collision", pairs=new[:4])
                self._halt("collision")
            self._contacts = set(pairs)
            self.contact_n = self._spoon_contact_n(qo)
        elif not hit:
            self._contacts = set()
            self.contact_n = 0.0
        self._in_collision = hit
        # spoon, food, person
        spoon = spoon_position(self.q, self.arm)
        self.spoon_speed = float(np.linalg.norm(spoon - self._spoon)) / h
        self._spoon = spoon
        self._food(spoon)
        if self.drop_food and self.spoon_loaded and self.spoon_speed > 0.01:
            self.spoon_loaded, self.drop_food = False, False
        if self.person.lunging:                 # the head out on a lunge meets the bowl
            near, _ = self._bowl_nearest(head, None)
            r = float(np.linalg.norm(near - head))
            self.person.advance_lunge(self.t, r - self._head_r, (near - head) / max(r, 1e-9))
        for name in self.person.step(self.t, spoon, self.spoon_speed, self.spoon_loaded):
            if name == "bite_taken":
                self.spoon_loaded = False
            self._emit(name)
        self._check_cell()
        pitch = float(spoon_pitch(self.q))
        mouth = self._head + self.person.mouth_offset
        if self.mouth_source is not None:           # a twin of a real arm: the detected mouth
            seen = self.mouth_source()
            mouth = mouth if seen is None else np.asarray(seen, dtype=float)
        self.bowl_near_W, self.bowl_speed = self._bowl_nearest(mouth, h)
        for v in self.monitor.check(Sample(self.t, q_cmd, self.qd, self._drives, spoon,
                                           self.spoon_speed, pitch, mouth, nominal,
                                           bowl_W=self.bowl_near_W,
                                           bowl_speed=self.bowl_speed)):
            if self.monitor.counts[v.property] == 1:      # the first breach of each property
                self._emit("safety_violation", property=v.property, message=v.message)
        self._n += 1
        if self._n % 10 == 0:
            self.trace.append((self.t, *self.q, max(self.spoon_speed, self.bowl_speed),
                               float(np.linalg.norm(self.bowl_near_W - mouth))))
        if self.t >= self._next_frame_t - 1e-12:
            self._next_frame_t += 1.0 / self.options.camera_rate_hz
            if self.camera_on:
                self._frame_due = True                  # rendered when someone looks
            else:
                self._frame = CameraFrame(self.t, None, self._truth())
        if self.viz is not None and self.t >= self._next_viz_t - 1e-12:
            self._next_viz_t += 1.0 / self.options.meshcat_rate_hz
            self.diagram.ForcedPublish(self.context)

    def _spoon_bowl_boxes(self):
        """The spoon bowl's collision boxes on the tool body: ``[(R_BG, p_BG, half_size)]``.

        Its size is the URDF's (``spoon_bowl_collision`` on ``Link_tool``), read back from
        SceneGraph, so P12 judges the geometry that is simulated.
        """
        from pydrake.geometry import Box

        from ..errors import RobobkError

        insp = self.scene_graph.model_inspector()
        boxes = []
        for gid in self.plant.GetCollisionGeometriesForBody(self.tool_body):
            shape = insp.GetShape(gid)
            if isinstance(shape, Box):
                X = insp.GetPoseInFrame(gid)
                boxes.append((X.rotation().matrix(), np.array(X.translation()),
                              0.5 * np.array([shape.width(), shape.depth(), shape.height()])))
        if not boxes:
            raise RobobkError(f"the arm's tool body {self.arm.tool_frame!r} has no box collision "
                              f"geometry: P12 needs the spoon bowl's size (models/robobk.urdf)")
        return boxes

    @property
    def bowl_reach_m(self) -> float:
        """Farthest point of the spoon bowl from the tool frame's origin (m)."""
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        return max(float(np.max(np.linalg.norm(p + (corners * hs) @ R.T, axis=1)))
                   for R, p, hs in self._bowl_boxes)

    def _head_radius(self) -> float:
        """The radius of the person's head (its sphere collision, models/scene/person.sdf)."""
        from pydrake.geometry import Sphere

        insp = self.scene_graph.model_inspector()
        radii = [insp.GetShape(g).radius() for g in
                 self.plant.GetCollisionGeometriesForBody(self.person_body)
                 if isinstance(insp.GetShape(g), Sphere)]
        return max(radii) if radii else 0.0

    def _bowl_nearest(self, mouth, h):
        """The spoon bowl's point nearest the mouth (world) and that material point's speed
        (``h`` None: the point only, the speed 0 and the last poses kept)."""
        X = self.plant.EvalBodyPoseInWorld(self.plant_context, self.tool_body)
        R_WB, p_WB = X.rotation().matrix(), np.array(X.translation())
        best, best_d, speed = None, math.inf, 0.0
        poses = []
        for i, (R_BG, p_BG, hs) in enumerate(self._bowl_boxes):
            R, p = R_WB @ R_BG, R_WB @ p_BG + p_WB
            poses.append((R, p))
            c = np.clip(R.T @ (mouth - p), -hs, hs)      # nearest point in the box's frame
            w = R @ c + p
            d = float(np.linalg.norm(w - mouth))
            if d < best_d or best is None:
                best, best_d = w, d
                if self._bowl_prev is not None and h is not None:
                    Rp, pp = self._bowl_prev[i]
                    speed = float(np.linalg.norm(w - (Rp @ c + pp))) / h
                else:
                    speed = 0.0
        if h is not None:
            self._bowl_prev = poses
        return best, speed

    def _torques(self, qd, qdd):
        """DH joint torques the motion needs (inertia, Coriolis, gravity, the food on the spoon)."""
        p, ctx = self.plant, self.plant_context
        sign = self.arm.urdf_sign
        v = p.GetVelocities(ctx)
        v[:] = 0.0
        vdot = np.zeros_like(v)
        for i, j in enumerate(self._v_idx):
            v[j] = sign[i] * qd[i]
            vdot[j] = sign[i] * qdd[i]
        p.SetVelocities(ctx, v)
        f = self._forces
        f.SetZero()
        p.CalcForceElementsContribution(ctx, f)
        if self.spoon_loaded:
            from pydrake.multibody.math import SpatialForce
            g = np.array([0.0, 0.0, -self.arm.gravity * self.options.food_mass_kg])
            self.tool_body.AddInForce(ctx, np.zeros(3), SpatialForce(np.zeros(3), g),
                                      p.world_frame(), f)
        tau = p.CalcInverseDynamics(ctx, vdot, f)
        return sign * tau[self._v_idx]

    def _food(self, spoon):
        r = float(np.hypot(*(spoon[:2] - self.bowl_W[:2])))
        inside = r < 0.05 and spoon[2] < self.bowl_W[2] + 0.012
        if inside and self.portions > 0:
            self._in_food = True
        elif self._in_food and spoon[2] > self.bowl_W[2] + 0.03:
            self._in_food = False
            if abs(float(spoon_pitch(self.q))) < math.radians(20) and not self.spoon_loaded:
                if self.empty_scoops > 0:
                    self.empty_scoops -= 1
                    return
                self.spoon_loaded = True
                self.portions -= 1

    def _capture(self) -> CameraFrame:
        truth = self._truth()
        image = None
        if self.camera_on:
            img = self.sensor.color_image_output_port().Eval(self.sensor_context)
            # the pinhole render, through the lens of models/camera.yaml (its distortion)
            image = self.cam.distort(np.array(img.data[:, :, :3], copy=True))
        return CameraFrame(self.t, image, truth)

    def _truth(self) -> dict:
        X_WB = self.plant.EvalBodyPoseInWorld(self.plant_context, self.cam_body)
        X_WC = X_WB.multiply(self.X_BC)
        mouth = self.person.mouth(self.t)
        p_C = X_WC.inverse().multiply(mouth)
        c = self.cam
        vis = False
        u = v = None
        if p_C[2] > 0.05:
            u = c.fx * p_C[0] / p_C[2] + c.cx
            v = c.fy * p_C[1] / p_C[2] + c.cy
            vis = 0 <= u < c.width and 0 <= v < c.height and self.person.face_visible
        carer = self.person.caregiver_head(self.t)
        carer_px = None
        if carer is not None:
            q_C = X_WC.inverse().multiply(carer + CAREGIVER_MOUTH)
            if q_C[2] > 0.05:
                carer_px = (float(c.fx * q_C[0] / q_C[2] + c.cx), float(c.fy * q_C[1] / q_C[2] + c.cy))
        return {"caregiver_mouth_px": carer_px,
                "mouth_visible": bool(vis), "mouth_px": None if u is None else (float(u), float(v)),
                "mouth_distance_m": float(p_C[2]), "mouth_W": tuple(float(x) for x in mouth),
                "mouth_open": bool(self.person.mouth_open),
                # what the simulated sensor of a run without rendering reports: the face
                # textures' inner-lip gap / mouth width, seen frontally (docs/vision.md)
                "mouth_open_ratio": (TEXTURE_RATIO[bool(self.person.mouth_open)] if vis else None),
                "portions": self.portions, "bowl_visible": True, "spoon_loaded": self.spoon_loaded}
