"""The meal the panel serves: :mod:`robobk.meal`'s assembly over the plant ``serve`` asks for.

``assemble`` plans the meal (every pre-run check runs before a plant is built or a port
opened) and binds it to one of three plants — ``drake`` (the simulated arm with its camera
and the simulated person), ``ideal`` (perfect steppers, the camera's ground truth always
showing food and a centred face: fast runs, tests, benchmarks) or ``serial`` (the firmware
on a port, or ``sim`` for simavr, with a Drake twin).  With ``mouth_open`` the approach
starts when the person opens their mouth and the bite counts when it closes
(:mod:`robobk.feeding.mouth`).

Examples
--------
>>> asm = assemble(plant="ideal", bites=2)
>>> asm.mode, asm.supervisor.place, asm.meal.bites
('sim', 'X0', 2)
>>> asm.close()
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

__all__ = ["PanelAssembly", "assemble", "PLANTS"]

PLANTS = ("drake", "ideal", "serial")


@dataclass
class PanelAssembly:
    supervisor: object
    plant: object
    meal: object
    mode: str                       # "sim" or "hardware"
    plan: object                    # robobk.meal.MealPlan
    log_path: str | None = None
    mouth_open: bool = False
    person: object = None
    camera: object = None           # a vision source the page shows instead of the plant's camera
    closers: list[Callable[[], None]] = field(default_factory=list)

    @property
    def limits(self):
        return self.plan.limits

    @property
    def params(self):
        return self.plan.params

    def close(self) -> None:
        for fn in self.closers:
            fn()
        self.closers.clear()


def assemble(plant: str = "drake", bites: int = 3, port: str | None = None, scenario=None,
             person=None, log_path=None, camera: bool = True, mouth_open: bool = False,
             hardware=None, meta: dict | None = None, panel=None,
             camera_source=None, profile=None) -> PanelAssembly:
    """Plan the meal, build the plant and bind them; see the module notes.

    ``panel`` is the panel's configuration (``models/panel.yaml`` by default).  With the
    camera on, the feeding actions see through vision's detectors on pixels (as in
    ``simulate`` and ``run``); the ideal plant renders nothing, so the simulated sensor
    stands in.  ``camera_source`` (a vision source): on the firmware the actions see it
    instead of the twin's camera; on a simulated arm the page shows it.  ``profile``: the
    person's stand-off, speeds and eye spacing (checked by ``plan_meal``).

    Raises
    ------
    DataFileError, RobobkError
        A bad data file or option (before anything moves).
    """
    from .. import meal as meals
    from ..errors import RobobkError
    from ..sim.person import PersonScript, load_person
    from ..supervisor import JsonlLog, MemoryLog
    from ..feeding.mouth import mouth_actions, mouth_plan

    if plant not in PLANTS:
        raise RobobkError(f"plant: expected one of {', '.join(PLANTS)}, found {plant!r}")
    if plant == "serial" and not port:
        raise RobobkError("--port: expected a serial port, a pyserial URL or 'sim', found none")
    if plant == "serial" and port != "sim" and camera_source is None:
        # a real arm acts on its own camera, never on the twin's view of an invented person
        raise RobobkError("--camera: a real arm acts on its own camera; expected --camera SRC "
                          "(an index, a device, a URL, a video or an image folder), found none")
    plan = meals.plan_meal(bites, scenario, firmware=plant == "serial", profile=profile)
    if panel is None:
        from .config import load_panel_config
        panel = load_panel_config(net=plan.net)
    mcfg = panel.mouth_open
    if mouth_open:
        plan = mouth_plan(plan, mcfg)               # checks the thresholds first
    script = person if isinstance(person, PersonScript) else load_person(person)
    poses, twin, perception, page_camera = plan.poses, None, None, None
    if plant == "ideal":
        from ..plants.ideal import IdealPlant, truth_frames

        p, mode = IdealPlant(q0=poses["home"], frame_source=truth_frames()), "sim"
        page_camera = camera_source
    else:
        from ..plants.drake import DrakePlant, DrakePlantOptions
        from ..vision.perception import CameraPerception

        external = plant == "serial" and camera_source is not None
        if plant == "serial":
            from ..config.options import load_options

            # a real arm homes to what doctor measured and stored (robobk run does the same)
            opts = load_options(hardware, poses["home"] if port == "sim" else None,
                                measured=port != "sim")
        from .camera import FPS           # the page's camera view: a frame each 1/FPS s
        drake = DrakePlant(plan.scenario, script, DrakePlantOptions(camera=camera and not external,
                                                                       camera_rate_hz=FPS),
                           q0=poses["home"], limits=plan.limits)
        if plant == "drake":
            p, mode, page_camera = drake, "sim", camera_source
        else:
            from ..plants.serial import SerialPlant

            twin = drake
            try:
                p = SerialPlant(port, options=opts, twin=twin, require_stored_home=port != "sim")
            except BaseException:
                twin.close()
                raise
            mode = "hardware"
            if external:
                from ..vision.params import load_vision_params
                from ..vision.sources import ExternalCamera

                p = ExternalCamera(p, camera_source, load_vision_params().stale_s)
        if camera or external:
            perception = CameraPerception(bowl_W=drake.bowl_W, arm=p.arm)
            if profile is not None and profile.eye_distance_mm is not None:
                perception.vision.set_eye_distance(profile.eye_distance_mm / 1000.0)
    if perception is None:
        # chosen, not defaulted: a simulated arm without a camera (or the ideal plant, which
        # renders nothing); a real arm has its camera (checked above)
        from ..sim.perception import SimulatedPerception
        perception = SimulatedPerception()
    log = JsonlLog(log_path) if log_path is not None else MemoryLog()
    info = {"runner": "robobk serve", "plant": plant, "port": port, "bites": bites,
            "person": script.name, "mouth_open": mouth_open, **(meta or {})}
    a = meals.assemble(plan, p, log, info, twin=twin, perception=perception,
                       actions=(lambda table, meal: mouth_actions(table, meal, mcfg)) if mouth_open else None)
    closers = [p.close] + ([camera_source.close] if camera_source is not None else [])
    return PanelAssembly(a.supervisor, p, a.meal, mode, plan,
                         log_path=None if log_path is None else str(log_path),
                         mouth_open=mouth_open, person=script, camera=page_camera,
                         closers=closers)
