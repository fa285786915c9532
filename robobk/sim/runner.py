"""A whole meal, simulated: the feeding net's supervisor driving the Drake plant.

:func:`run_meal` plans and checks the meal with :mod:`robobk.meal` (the one assembly,
shared with ``robobk run``), builds the :class:`~robobk.plants.drake.DrakePlant` with the
person script, presses start (u1) and
steps until the meal ends, the robot rests in a latched state, or the time
limit passes.  The result's ``summary`` is what ``robobk simulate --json``
prints.

Examples
--------
>>> r = run_meal(bites=1, camera=False)
>>> r.summary["bites_delivered"], r.summary["final_place"]
(1, 'X0')
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from ..config.paths import NET_FILE
from ..feeding.actions import Meal
from ..meal import RESTING
from ..supervisor import JsonlLog, MemoryLog, Supervisor
from .person import PersonScript, load_person
from ..audit import TrajectoryRecorder

__all__ = ["run_meal", "MealResult", "NET_FILE", "RESTING"]


@dataclass
class MealResult:
    summary: dict
    supervisor: Supervisor
    plant: object
    meal: Meal
    timeline: list = field(default_factory=list)   # (t, place)


from .vision_score import ScoredPerception


def run_meal(bites: int = 3, scenario=None, person=None, seed: int = 0, camera: bool = True,
             meshcat=None, log_path=None, net_path=None, supervisor_path=None,
             max_sim_s: float | None = None, rest_s: float = 2.0, progress=None,
             step_s: float | None = None, plant=None, mouth_open: bool = False,
             profile=None) -> MealResult:
    """Run a simulated meal; see the module notes.

    Parameters
    ----------
    bites : int
        Bites to deliver before the robot stops the meal (u10 in X7).
    scenario, person, net_path, supervisor_path : path or None
        Data files (defaults: ``models/scenario.yaml``, ``models/person.yaml``,
        ``models/feeding.net.yaml``, ``models/supervisor.yaml``); ``person`` may
        be a short name (``estop`` → ``models/person_estop.yaml``).
    camera : bool
        Render the arm camera at 10 Hz (ground truth is computed either way).
    meshcat : pydrake.geometry.Meshcat or None
        Publish the scene to this Meshcat.
    log_path : path or None
        The JSONL log (in memory when ``None``).
    max_sim_s : float or None
        Simulated-time limit (default 60 s per bite + 60 s).
    rest_s : float
        Stop after this long in X8/X9/X10 with nothing left for the person to do.
    progress : callable or None
        ``progress(supervisor, meal)`` after every supervisor step.
    plant : DrakePlant or None
        Reuse this plant (it is reset to the home pose with the person script;
        building Drake's diagram is the slow part of a short run).
    mouth_open : bool
        "Open your mouth for the next bite" (:mod:`robobk.feeding.mouth`): the approach
        starts when the person opens the mouth, the bite counts when it closes.
    profile : robobk.profiles.Profile or None
        The person's settings: the stand-off and speeds (checked by ``plan_meal``), the eye
        spacing (on pixels only).  Bites and mouth-open are the caller's (``robobk simulate``).
    """
    from ..config.crosscheck import check_person_script
    from ..meal import assemble, meal_ended, outcome, plan_meal
    from ..plants.drake import DrakePlant, DrakePlantOptions

    plan = plan_meal(bites, scenario, net_path, supervisor_path, profile=profile)
    gate = None
    if mouth_open:
        from ..feeding.mouth import load_mouth_params, mouth_actions, mouth_plan

        mcfg = load_mouth_params()
        plan = mouth_plan(plan, mcfg)
        gate = lambda table, meal: mouth_actions(table, meal, mcfg)  # noqa: E731
    script = person if isinstance(person, PersonScript) else load_person(person)
    check_person_script(plan.net, script, None if isinstance(person, PersonScript) else person)
    poses, limits = plan.poses, plan.limits
    opts = DrakePlantOptions(camera=camera, seed=seed, **({"step_s": step_s} if step_s else {}))
    if plant is None:
        plant = DrakePlant(plan.scenario, script, opts, meshcat=meshcat, q0=poses["home"],
                           limits=limits)
    else:
        plant.reset(poses["home"], script, camera=camera, limits=limits)
    # with the camera on the detectors decide, on rendered pixels; without it the simulated
    # sensor stands in; either way the scorer only compares answers with the truth
    if camera:
        from ..vision.perception import CameraPerception
        inner = CameraPerception(bowl_W=plant.bowl_W, arm=plant.arm)
    else:
        from .perception import SimulatedPerception
        inner = SimulatedPerception()
    if profile is not None and profile.eye_distance_mm is not None and camera:
        inner.vision.set_eye_distance(profile.eye_distance_mm / 1000.0)   # the person's own
    perception = ScoredPerception(inner)
    log = JsonlLog(log_path) if log_path is not None else MemoryLog()
    sc = plan.scenario
    meta = {"runner": "robobk simulate", "bites": bites, "scenario": str(sc.path("scene").parent / "scenario.yaml")
            if scenario is None else str(scenario),
            "person": script.name,
            "person_file": None if person is None or isinstance(person, PersonScript) else str(person),
            "seed": seed, "camera": camera, "mouth_open": mouth_open, "net_file": plan.net_file,
            "supervisor_file": plan.supervisor_file,
            "profile": None if profile is None else {"name": profile.name, **profile.settings()}}
    a = assemble(plan, plant, log, meta, perception=perception, actions=gate)
    sup, meal, timeline = a.supervisor, a.meal, a.trail
    recorder = TrajectoryRecorder(log, plant.monitor, sup.now())
    max_sim_s = max_sim_s if max_sim_s is not None else 60.0 * bites + 60.0
    until = meal_ended(plant, rest_s, person=plant.person, wait_timers=True)

    wall0 = time.perf_counter()
    cb = (lambda s: progress(s, meal)) if progress is not None else None
    if bites > 0:
        sup.post("u1", source="user", data={"note": "start the meal"})
        finished = sup.run(until, max_sim_s, on_step=cb)
    else:                                   # nothing to eat: the robot stays parked
        sup.step()
        finished = True
    wall = time.perf_counter() - wall0
    recorder.finish(sup.now())
    sup.close()
    summary = _summary(sup, plant, meal, timeline, wall, finished)
    verdict = outcome(a, summary["violations"])
    summary["ok"], summary["why"] = verdict["ok"], verdict["why"]
    return MealResult(summary, sup, plant, meal, timeline)


def _summary(sup, plant, meal, timeline, wall, finished) -> dict:
    mon = plant.monitor.summary()
    fault_names = {"stall", "limit", "collision", "link_lost", "camera_lost", "estop_pressed",
                   "safety_violation"}
    faults = [{"t": round(ev.time, 4), "event": ev.name, "data": dict(ev.data)}
              for ev in sup.plant_events if ev.name in fault_names]
    fired = sup.fired
    bt = meal.bite_times
    per_bite = [round(b - a, 3) for a, b in zip([0.0] + bt[:-1], bt)]
    return {
        "vision": meal.perception.summary() if hasattr(meal.perception, "summary") else None,
        "faces_lost": meal.faces_lost,
        "bites_requested": meal.bites,
        "bites_delivered": meal.bites_delivered,
        "time_per_bite_s": per_bite,
        "mean_time_per_bite_s": round(sum(per_bite) / len(per_bite), 3) if per_bite else None,
        "violations": mon["violations"],
        "violation_counts": mon["violation_counts"],
        "safety_verdict": "pass" if not mon["violations"] else "fail",
        "sim_time_s": round(sup.now(), 4),
        "wall_time_s": round(wall, 4),
        "real_time_factor": round(sup.now() / wall, 2) if wall > 0 else None,
        "min_mouth_distance_m": mon["min_mouth_distance_m"],
        "min_spoon_centre_distance_m": mon["min_spoon_centre_distance_m"],
        "peak_speed_near_face_mps": mon["peak_speed_near_face_mps"],
        "peak_torque_ratio": mon["peak_torque_ratio"],
        "final_place": sup.place,
        "drives_enabled": plant.drives_enabled,
        "faults": faults,
        "finished": bool(finished),
        "halted": sup.halted,
        "fired": len(fired),
        "rejected": len(sup.rejected),
        "trail": [p for _, p in timeline],
        "person": plant.person.script.name,
        "bites_taken_by_person": plant.person.bites_taken,
    }

