"""Turning a :class:`~robobk.campaign.scenarios.Scenario` into a person and a faulty plant.

Faults a person causes (the e-stop, a pause, a push, an overload, turning away, leaving)
become behaviours of the simulated person's script; faults of the machine (the camera,
the clock, the motor power) are injected by :class:`FaultyPlant`, a thin layer *below*
the supervisor that passes everything else through to the real plant.  The plant under
it keeps its own time and its safety monitor (ground truth, for judging only).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .scenarios import Scenario

__all__ = ["person_script", "FaultyPlant", "PLANT_FAULTS", "CAMERA_LOST_REPORT_S",
           "with_lookalike_face"]

#: faults the plant layer injects (the others are the person's)
PLANT_FAULTS = ("camera_lost", "camera_frozen", "false_face", "lookalike_face", "lighting",
                "defocus", "sensor_noise", "clock_jump", "power_loss", "spoon_empty",
                "food_falls", "load_cell_dead", "load_cell_drift")
#: a camera driver reports a lost camera after this long without a frame
CAMERA_LOST_REPORT_S = 0.2


def person_script(scenario: Scenario, capacity_Nm):
    """The person of ``scenario``: its behaviour plus the faults a person causes."""
    from ..sim.person import Behaviour, Caregiver, HeadMotion, PersonScript, Trigger

    rng = np.random.default_rng(np.random.SeedSequence([scenario.seed, scenario.index, 1]))
    acts = []
    place = f"X{1 + int(rng.integers(7))}"
    after = round(float(rng.uniform(0.0, 2.0)), 3)
    if scenario.behaviour == "turning_away":
        acts.append(Behaviour("turn_away", Trigger(place="X4", after_s=after),
                              duration_s=round(float(rng.uniform(1.0, 8.0)), 3)))
    elif scenario.behaviour == "leaving":
        d = None if rng.random() < 0.3 else round(float(rng.uniform(2.0, 12.0)), 3)
        acts.append(Behaviour("leave_view", Trigger(place="X3", after_s=after), duration_s=d))
    elif scenario.behaviour == "pausing":
        acts.append(Behaviour("ask_pause", Trigger(place=place, after_s=after)))
    elif scenario.behaviour == "pressing_stop":
        acts.append(Behaviour("press_estop", Trigger(place=place, after_s=after)))
    for f in scenario.faults:
        if f.kind == "estop":
            acts.append(Behaviour("press_estop", Trigger(at_s=f.at_s)))
        elif f.kind == "pause":
            acts.append(Behaviour("ask_pause", Trigger(at_s=f.at_s)))
        elif f.kind in ("push", "stall"):
            j = int(f.joint[1]) - 1
            acts.append(Behaviour("overload", Trigger(at_s=f.at_s), duration_s=f.duration_s,
                                  joint=f.joint, torque_Nm=round(f.size * float(capacity_Nm[j]), 4)))
        elif f.kind == "face_lost":
            acts.append(Behaviour("turn_away", Trigger(place="X5", after_s=f.at_s),
                                  duration_s=f.duration_s))
        elif f.kind in ("head_lunge", "head_lean"):
            acts.append(_lunge(scenario, f))
        elif f.kind == "head_turn":
            acts.append(Behaviour("turn_head", Trigger(at_s=f.at_s), duration_s=f.duration_s,
                                  yaw_deg=f.size))
        elif f.kind == "person_leaves":
            acts.append(Behaviour("leave_view", Trigger(at_s=f.at_s), duration_s=f.duration_s))
        elif f.kind == "second_face":         # walks in, stays (duration_s), leans in (size s on)
            carer = Caregiver()
            acts.append(Behaviour("caregiver_enters", Trigger(at_s=f.at_s), duration_s=f.duration_s))
            acts.append(Behaviour("caregiver_leans",
                                  Trigger(at_s=round(f.at_s + carer.walk_s + f.size, 3))))
    sway = HeadMotion(amplitude_m=(scenario.sway_m,) * 3)
    carer = Caregiver() if any(f.kind == "second_face" for f in scenario.faults) else None
    return PersonScript(name=f"campaign-{scenario.seed}-{scenario.index}",
                        description=scenario.behaviour, head_motion=sway, behaviours=acts,
                        caregiver=carer)


#: the head's speed (m/s) of a lunge, and of leaning in
LUNGE_SPEED_MPS = {"head_lunge": (0.15, 0.5), "head_lean": (0.01, 0.05)}
#: ... at a spoon this near the mouth (the stand-off is 67 mm; a lunge reaches 60 mm)
LUNGE_WITHIN_M = 0.075


def _lunge(scenario: Scenario, f):
    """The person's ``lunge`` for a ``head_lunge`` or ``head_lean`` fault: from ``at_s`` on, the
    first time the spoon is within ``LUNGE_WITHIN_M`` of the mouth (a person lunges at a spoon
    in reach); its speed drawn from the scenario and the fault's moment (a shrunk scenario
    keeps it)."""
    from ..sim.person import Behaviour, Trigger

    rng = np.random.default_rng(np.random.SeedSequence(
        [scenario.seed, scenario.index, 4, int(round(f.at_s * 1000))]))
    speed = round(float(rng.uniform(*LUNGE_SPEED_MPS[f.kind])), 3)
    return Behaviour("lunge", Trigger(at_s=f.at_s, spoon_within_m=LUNGE_WITHIN_M),
                     duration_s=f.duration_s, speed_mps=speed,
                     push_n=f.size)


class FaultyPlant:
    """A plant whose camera, clock and motor power fail as ``faults`` say.

    Every attribute it does not define is the wrapped plant's.  Fault times are the
    wrapped plant's (true) time; :meth:`now` and event times include a clock jump.
    """

    def __init__(self, plant, faults):
        self.inner = plant
        self.faults = sorted((f for f in faults if f.kind in PLANT_FAULTS), key=lambda f: f.at_s)
        self.offset = 0.0
        self._started: set[int] = set()
        self._ended: set[int] = set()
        self._active: dict[str, object] = {}      # kind -> fault (camera faults)
        self._frozen = None
        self._pending: list = []                  # (due, name, data)
        self.injected: list[dict] = []            # what was done, when (for the report)

    def __getattr__(self, name):
        return getattr(self.inner, name)

    # -- the protocol, where faults change it ---------------------------------------------
    def now(self) -> float:
        return self.inner.now() + self.offset

    def advance(self, dt: float) -> None:
        self.inner.advance(dt)
        self._apply()

    def events(self):
        from ..plants.base import PlantEvent

        out = [PlantEvent(e.name, e.time + self.offset, e.data) if self.offset else e
               for e in self.inner.events()]
        t = self.inner.now()
        for item in [p for p in self._pending if p[0] <= t + 1e-12]:
            self._pending.remove(item)
            out.append(PlantEvent(item[1], t + self.offset, item[2]))
        return out

    def camera_frame(self):
        if "camera_lost" in self._active:
            return None
        if "camera_frozen" in self._active:
            return self._frozen
        frame = self.inner.camera_frame()
        fake = self._active.get("false_face")
        if fake is not None and frame is not None:
            frame = _with_false_face(frame, fake.size)
        twin = self._active.get("lookalike_face")
        if twin is not None and frame is not None:
            frame = with_lookalike_face(frame, twin.size)
        light = self._active.get("lighting")
        if light is not None and frame is not None and frame.image is not None:
            frame = _with_lighting(frame, light.size)
        for kind in ("defocus", "sensor_noise"):
            f = self._active.get(kind)
            if f is not None and frame is not None and frame.image is not None:
                frame = _with_optics(frame, kind, f.size)
        return frame

    @property
    def drives_enabled(self) -> bool:
        return self.inner.drives_enabled

    def joint_state(self):
        return self.inner.joint_state()

    # -- scheduling ---------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """Every fault has started and every one with a duration has ended."""
        return all(i in self._started and (f.duration_s is None or i in self._ended
                                           or f.kind in ("clock_jump",))
                   for i, f in enumerate(self.faults)) and not self._pending

    def _apply(self) -> None:
        t = self.inner.now()
        for i, f in enumerate(self.faults):
            if i not in self._started and t >= f.at_s:
                self._started.add(i)
                self._start(f, t)
            elif (i in self._started and i not in self._ended and f.duration_s is not None
                  and t >= f.at_s + f.duration_s):
                self._ended.add(i)
                self._end(f, t)

    def _start(self, f, t) -> None:
        self.injected.append({"t": round(t, 4), "fault": f.kind, "what": "start"})
        if f.kind == "clock_jump":
            self.offset += f.size
        elif f.kind == "power_loss":
            self.inner.disable_drives()
        elif f.kind in ("spoon_empty", "food_falls", "load_cell_dead", "load_cell_drift"):
            _spoon_fault(self.inner, f, t, True)
        elif f.kind == "camera_frozen":
            self._frozen = self.inner.camera_frame()
            self._active[f.kind] = f
        else:
            self._active[f.kind] = f
            if f.kind == "camera_lost":
                self._pending.append((t + CAMERA_LOST_REPORT_S, "camera_lost",
                                      {"after_s": CAMERA_LOST_REPORT_S}))

    def _end(self, f, t) -> None:
        self.injected.append({"t": round(t, 4), "fault": f.kind, "what": "end"})
        if f.kind == "power_loss":
            pass            # power comes back, the drivers stay off until the host enables them
        elif f.kind in ("load_cell_dead", "load_cell_drift"):
            _spoon_fault(self.inner, f, t, False)
        else:
            self._active.pop(f.kind, None)
            if f.kind == "camera_lost":
                self._pending = [p for p in self._pending if p[1] != "camera_lost"]


def _spoon_fault(plant, f, t, on: bool) -> None:
    """The spoon's faults on the Drake plant: its food (``spoon_empty``, ``food_falls``) and
    its load cell (``load_cell_dead``, ``load_cell_drift``: on, then off at their end).  On the
    simulated firmware they go to the twin, whose food and cell drive the emulated HX711."""
    plant = getattr(plant, "twin", None) or plant
    if f.kind == "spoon_empty":
        plant.empty_scoops += int(f.size)
    elif f.kind == "food_falls":
        plant.drop_food = True
    elif f.kind == "load_cell_dead":
        plant.cell.dead = on
    else:
        plant.cell.drift_n_per_s, plant.cell.drift_from_s = (f.size, t) if on else (0.0, 0.0)


def _with_false_face(frame, offset_px: float):
    """``frame`` as a camera would show it with a face ``offset_px`` beside the real face (or,
    when the face is not in view, where the face would be).

    A rendered frame gets one in its pixels (the face photograph of the simulated person,
    drawn at the real face's scale: the detectors must tell the two apart, or not); a frame
    without an image (the simulated sensor's) gets its report moved.  The injector places
    it from the simulator's truth: it is the world misbehaving, not the robot deciding."""
    truth = dict(frame.truth)
    if truth.get("mouth_px") is None:
        return frame
    u, v = truth["mouth_px"]
    if frame.image is not None:
        return replace(frame, image=paste_face(frame.image, (float(u) + offset_px, float(v)),
                                               truth["mouth_distance_m"]))
    truth["mouth_px"] = (float(u) + offset_px, float(v))
    truth["mouth_visible"] = True
    return replace(frame, truth=truth)


def with_lookalike_face(frame, offset_px: float):
    """``frame`` with a picture of the person's own face *as this camera sees it now* drawn
    ``offset_px`` beside it (opaque, over it where they overlap): the person's size, shape and
    view, so no measure of one face tells the two apart (H7's false face of the person's own
    shape: a photograph of the person, a likeness).  The region copied is the face
    photograph's extent at the real face's distance, around the real mouth (the injector
    places it from the simulator's truth); a frame without an image gets its report moved, as
    :func:`_with_false_face` does."""
    truth = dict(frame.truth)
    if truth.get("mouth_px") is None or truth.get("mouth_distance_m", 0.0) <= 0.05:
        return frame
    u, v = (float(x) for x in truth["mouth_px"])
    if frame.image is None:
        truth["mouth_px"], truth["mouth_visible"] = (u + offset_px, v), True
        return replace(frame, truth=truth)
    from ..vision.camera import load_camera

    tex, (mx, my), m_per_px = _face_texture()
    s = load_camera().fx * m_per_px / truth["mouth_distance_m"]
    img = frame.image
    H, W = img.shape[:2]
    x0, y0 = round(u - mx * s), round(v - my * s)
    ay, by = max(0, y0), min(H, round(y0 + tex.shape[0] * s))
    dx = int(round(offset_px))
    ax, bx = max(0, x0, -dx), min(W, round(x0 + tex.shape[1] * s), W - dx)  # source columns
    if ax >= bx or ay >= by:
        return frame
    out = np.array(img, copy=True)
    out[ay:by, ax + dx:bx + dx] = img[ay:by, ax:bx]
    return replace(frame, image=out)


def _with_lighting(frame, size: float):
    """``frame`` under the fault's light (:func:`robobk.sim.lighting.relight`): ``size`` > 0
    a dark room at that level, < 0 a window behind the person; the noise is drawn from the
    frame's time, so a frame is always lit the same way."""
    from ..sim.lighting import relight

    kind = "dim" if size > 0 else "backlit"
    seed = int(round(frame.time * 1000)) & 0xFFFFFFFF
    return replace(frame, image=relight(frame.image, kind, abs(size), seed))


def _with_optics(frame, kind: str, size: float):
    """``frame`` through a lens out of focus (``defocus``: a blur of ``size`` px) or a noisy
    sensor (``sensor_noise``: ``size`` grey levels, drawn from the frame's time)
    (:mod:`robobk.sim.optics`)."""
    from ..sim.optics import defocus, sensor_noise

    if kind == "defocus":
        return replace(frame, image=defocus(frame.image, size))
    return replace(frame, image=sensor_noise(frame.image, size,
                                             int(round(frame.time * 1000)) & 0xFFFFFFFF))


def paste_face(image, mouth_px, distance_m: float, fx: float | None = None):
    """A copy of ``image`` with the simulated person's face photograph drawn opaque, its
    mouth at ``mouth_px``, at the size a face ``distance_m`` from the camera has."""
    import cv2

    from ..vision.camera import load_camera

    tex, mouth_tex, m_per_px = _face_texture()
    fx = fx if fx is not None else load_camera().fx
    if distance_m <= 0.05:
        return image
    scale = fx * m_per_px / distance_m                       # image px per texture px
    h, w = (max(1, round(n * scale)) for n in tex.shape[:2])
    if h > 4 * image.shape[0] or w > 4 * image.shape[1]:
        return image                                         # nearer than any camera focuses
    patch = cv2.resize(tex, (w, h), interpolation=cv2.INTER_AREA)
    x0 = round(mouth_px[0] - mouth_tex[0] * scale)
    y0 = round(mouth_px[1] - mouth_tex[1] * scale)
    out = np.array(image, copy=True)
    H, W = out.shape[:2]
    ax, ay, bx, by = max(0, x0), max(0, y0), min(W, x0 + w), min(H, y0 + h)
    if ax < bx and ay < by:
        out[ay:by, ax:bx] = patch[ay - y0:by - y0, ax - x0:bx - x0, :out.shape[2]]
    return out


def _face_texture():
    """(RGB texture, its mouth in texture px, metres per texture px) of the closed-mouth face,
    read once; the size comes from its OBJ quad (models/scene/face_closed.obj)."""
    global _FACE
    if _FACE is None:
        import cv2

        from ..config.paths import MODELS_DIR

        scene = MODELS_DIR / "scene"
        tex = cv2.cvtColor(cv2.imread(str(scene / "face_closed.png")), cv2.COLOR_BGR2RGB)
        verts = np.array([[float(x) for x in line.split()[1:]]
                          for line in (scene / "face_closed.obj").read_text().splitlines()
                          if line.startswith("v ")])
        width_m = float(verts[:, 1].max() - verts[:, 1].min())
        m_per_px = width_m / tex.shape[1]
        # the quad's origin is the mouth: vertex 1 is the bottom-left corner (y = +left, z up)
        left_m, top_m = float(verts[:, 1].max()), float(verts[:, 2].max())
        _FACE = (tex, (left_m / m_per_px, top_m / m_per_px), m_per_px)
    return _FACE


_FACE = None
