"""Run one campaign scenario, and shrink a failing one.

:func:`run_scenario` assembles the meal with :mod:`robobk.meal` (the one assembly every
runner uses) on a plant reused across scenarios (building Drake's diagram is the slow part
of a short run) and built without a renderer (nothing is rendered, and a render engine
would be re-posed at every step), wraps the plant in the scenario's faults, presses start, and checks after
every supervisor step (:class:`~robobk.campaign.checks.StepChecker`).

:func:`shrink` removes faults (and then the person's behaviour) from a failing scenario
for as long as it still fails, so the scenario that is reported is the shortest fault
sequence that still breaks a check.
"""

from __future__ import annotations

import time

import numpy as np

from .checks import StepChecker
from .inject import FaultyPlant, person_script
from .panel import PanelClient
from .sim_faults import SIM_FAULTS
from .scenarios import Scenario

__all__ = ["run_scenario", "rerun_records", "shrink", "CampaignSettings", "CAMERAS", "MAX_SIM_S",
           "SIM_MAX_S", "REST_S"]

#: where the face and the food come from in a scenario (see :class:`CampaignSettings`)
CAMERAS = ("sensor", "pixels")
#: a scenario ends after this much simulated time at the latest ...
MAX_SIM_S = 45.0
#: on the simulated firmware (from the meal's start, after homing)
SIM_MAX_S = 16.0
#: ... or once the robot has rested this long with nothing left to happen
REST_S = 1.0

_PLANTS: dict = {}         # (plant kind, supervisor file) -> plant, one per worker process


class CampaignSettings:
    """What every scenario of a campaign shares (picklable: sent to every worker)."""

    def __init__(self, plant: str = "drake", supervisor_file=None, scenario_file=None,
                 net_file=None, max_sim_s: float | None = None, camera: str = "sensor",
                 faults=None):
        if camera not in CAMERAS:
            raise ValueError(f"camera: expected one of {', '.join(CAMERAS)}, found {camera!r}")
        if camera == "pixels" and plant != "drake":
            raise ValueError(f"camera: pixels needs the Drake plant (it renders), found plant "
                             f"{plant!r}")
        self.plant = plant
        #: sensor: the simulated sensor reports the face and food (fast, nothing rendered);
        #: pixels: the plant renders and the vision pipeline of a camera meal finds them, so
        #: the camera faults act on the images
        self.camera = camera
        if max_sim_s is None:
            max_sim_s = SIM_MAX_S if plant == "sim" else MAX_SIM_S
        self.supervisor_file = None if supervisor_file is None else str(supervisor_file)
        self.scenario_file = None if scenario_file is None else str(scenario_file)
        self.net_file = None if net_file is None else str(net_file)
        self.max_sim_s = max_sim_s
        #: the fault kinds scenarios draw from (None: every kind the plant injects)
        self.faults = None if faults is None else sorted(faults)

    def to_dict(self) -> dict:
        return dict(vars(self))


def _plan(settings: CampaignSettings):
    from ..meal import plan_meal

    key = ("plan", settings.supervisor_file, settings.scenario_file, settings.net_file,
           settings.plant)
    if key not in _PLANTS:
        _PLANTS[key] = plan_meal(1, scenario=settings.scenario_file, net_path=settings.net_file,
                                 supervisor_path=settings.supervisor_file,
                                 firmware=settings.plant == "sim")
    return _PLANTS[key]


def _drake_plant(plan, script, pixels: bool = False):
    """The process's Drake plant for ``plan`` (built once, reset for every scenario); with
    ``pixels`` one that renders its camera."""
    from ..plants.drake import DrakePlant, DrakePlantOptions

    key = ("drake", id(plan), pixels)
    plant = _PLANTS.get(key)
    if plant is None:
        plant = DrakePlant(plan.scenario, script,
                           DrakePlantOptions(camera=pixels, render=pixels),
                           q0=plan.poses["home"], limits=plan.limits)
        _PLANTS[key] = plant
    else:
        plant.reset(plan.poses["home"], script, camera=pixels, limits=plan.limits)
    return plant


def _perception(settings: CampaignSettings, plant):
    """What finds the face and the food, loaded once per process: the simulated sensor
    (no state between scenarios, only the camera's intrinsics), or with ``camera="pixels"``
    the camera meal's vision pipeline on the plant's rendered frames (reset per scenario)."""
    if settings.camera == "pixels":
        from ..vision.perception import CameraPerception

        key = ("pixels", id(plant))
        if key not in _PLANTS:
            _PLANTS[key] = CameraPerception(bowl_W=plant.bowl_W, arm=plant.arm)
        _PLANTS[key].reset()
        return _PLANTS[key]
    from ..sim.perception import SimulatedPerception

    if "perception" not in _PLANTS:
        _PLANTS["perception"] = SimulatedPerception()
    return _PLANTS["perception"]


def _sim_plant(plan, script, scenario):
    """The firmware in simavr (homed and parked) with the reused Drake twin following it,
    wrapped in the scenario's firmware-side faults (:mod:`robobk.campaign.sim_faults`)."""
    from ..config.options import load_options
    from ..plants.serial import SerialPlant
    from .sim_faults import SimFaults

    twin = _drake_plant(plan, script)
    serial = SerialPlant("sim", options=load_options(None, plan.poses["home"]), twin=twin)
    return serial, SimFaults(serial, scenario.faults, [scenario.seed, scenario.index, 3])


def _close_sim(serial, layer) -> None:
    layer.detach()
    serial.twin = None            # the twin is reused by the next scenario of this process
    serial.close()


def rerun_records(meta: dict) -> list[dict]:
    """Run again the scenario a campaign log's start record describes (``meta``); its
    log records (``robobk replay LOG --rerun`` compares their firings with the log's)."""
    from ..errors import DataFileError

    try:
        sc = Scenario.from_dict(meta["scenario"])
        settings = CampaignSettings(**meta["settings"])
    except (KeyError, TypeError, ValueError) as exc:
        raise DataFileError(None, "line 1", "a start record with the campaign's scenario and "
                            "settings", f"{type(exc).__name__}: {exc}") from None
    records: list[dict] = []
    run_scenario(sc, settings, records=records)
    return records


def run_scenario(scenario: Scenario, settings: CampaignSettings | None = None,
                 log_path=None, records: list | None = None) -> dict:
    """Run ``scenario``; returns its JSON-ready result (``violations`` empty when it passed).

    With ``log_path`` the supervisor's log is written there as JSONL (for
    ``robobk replay``); ``records``, a list, receives the log's records.  A scenario that
    raises is a failing result (check ``crash``), so a campaign reports it and goes on.
    """
    settings = settings or CampaignSettings()
    try:
        return _run(scenario, settings, log_path, records)
    except Exception as exc:  # noqa: BLE001 - a crash is a finding of the campaign, not its end
        import traceback

        where = traceback.extract_tb(exc.__traceback__)[-1]
        return {"index": scenario.index, "scenario": scenario.to_dict(), "kinds": scenario.kinds,
                "violations": [{"check": "crash", "t": None,
                                "message": f"{type(exc).__name__}: {exc} ({where.filename}:"
                                           f"{where.lineno})"}],
                "timed_exceeded": [], "stop_latency_s": None, "min_mouth_distance_m": None,
                "peak_speed_near_face_mps": None, "final_place": None, "drives_enabled": None,
                "finished": False, "sim_s": None, "steps": 0, "fired": 0, "bites": 0,
                "injected": [], "wall_s": None}


def _run(scenario, settings, log_path, records) -> dict:
    wall0 = time.perf_counter()
    plan = _plan(settings)
    script = person_script(scenario, _capacity(plan))
    layer = None
    if settings.plant == "sim":
        inner, layer = _sim_plant(plan, script, scenario)
        twin = inner.twin
    else:
        inner = twin = _drake_plant(plan, script, settings.camera == "pixels")
    try:
        return _run_on(scenario, settings, log_path, records, plan, inner, twin, layer, wall0)
    finally:
        if layer is not None:
            _close_sim(inner, layer)


def _run_on(scenario, settings, log_path, records, plan, inner, twin, layer, wall0) -> dict:
    from ..meal import assemble
    from ..supervisor import JsonlLog, MemoryLog

    rng = np.random.default_rng(np.random.SeedSequence([scenario.seed, scenario.index, 2]))
    twin.person.phase = rng.uniform(0.0, 2.0 * np.pi, 3)
    twin.person.home = twin.person.home + np.asarray(scenario.seat_m, dtype=float)
    twin._apply_positions()
    below = inner if layer is None else layer
    plant = FaultyPlant(below, [f for f in scenario.faults
                                if layer is None or f.kind not in SIM_FAULTS])
    meta = {"runner": "robobk safety", "scenario": scenario.to_dict(),
            "settings": settings.to_dict(), "bites": 1}
    log = MemoryLog() if log_path is None else _TeeLog(JsonlLog(log_path))
    if records is not None:
        log.records = records
    asm = assemble(plan, plant, log=log, meta=meta, perception=_perception(settings, inner))
    sup = asm.supervisor
    # the host watchdog judges the loop on the plant's true time: a clock_jump moves the clock
    # the supervisor's timers read, not the loop's progress (a jump tripped it at random)
    sup.watchdog.clock = below.now
    checker = StepChecker(plan.net, sup.config.emergency_label)
    # the panel's client, when the scenario makes it vanish: it holds the seat from the start
    panel = PanelClient(scenario.faults, inner.now) if PanelClient.needed(scenario.faults) else None
    on_step = checker if panel is None else (lambda s: (panel(s), checker(s)))
    t0 = 0.0 if layer is None else layer.t0          # the simulated firmware homed first
    until = _ended(plant, t0 + _last_fault_s(scenario), layer)

    sup.post("u1", source="user", data={"note": "start the meal"})
    finished = sup.run(until, t0 + settings.max_sim_s + plant.offset, on_step=on_step)
    checker(sup)
    violations = checker.violations + (panel.violations if panel is not None else [])
    # the logged waits against the verified timed bounds: reported, not yet a violation (on
    # the simulated firmware a stop over a dead link blocks the step ~1 s: docs/safety-campaign.md)
    timed_exceeded = _timed_violations(plan, log.records)
    if layer is not None:
        violations += layer.violations
    # the verdict in the log itself, before its end: a rerun must reproduce it
    log.write("campaign", sup.now(), violations=violations)
    sup.close()
    mon = twin.monitor.summary()
    extra = {}
    if settings.camera == "pixels":     # how many rendered frames the vision pipeline judged
        extra["frames_seen"] = asm.meal.perception.frames_seen
        # frames that showed a face besides the person's (reported, never the target)
        extra["other_face_frames"] = asm.meal.perception.vision.target.other_frames
    if layer is not None:
        plant.injected.extend(layer.injected)
        extra = {"pulse_latency_s": max(layer.pulse_latencies, default=None),
                 "frames_dropped": layer.frames_dropped, "link": dict(inner.link.stats)}
    return {
        "index": scenario.index,
        "scenario": scenario.to_dict(),
        "kinds": scenario.kinds,
        "violations": violations,
        "timed_exceeded": timed_exceeded,
        "stop_latency_s": max(checker.latencies) if checker.latencies else None,
        "min_mouth_distance_m": mon["min_mouth_distance_m"],
        "peak_speed_near_face_mps": mon["peak_speed_near_face_mps"],
        "final_place": sup.place,
        "drives_enabled": inner.drives_enabled,
        "finished": bool(finished),
        "sim_s": round(inner.now(), 3),
        "steps": checker.steps,
        "fired": len(sup.fired),
        "bites": asm.meal.bites_delivered,
        "injected": plant.injected + (panel.injected if panel is not None else []),
        "wall_s": round(time.perf_counter() - wall0, 4),
        **extra,
    }


def _timed_violations(plan, records) -> list:
    """The logged meal against the verified timed bounds (T1-T6 of the net's property file,
    robobk.timedlog): each wait beyond its bound is a violation named by the property."""
    from ..timedlog import check_log, load_timed_properties, violations

    props = load_timed_properties(plan.net, plan.net_file)
    return violations(check_log(records, props)) if props is not None else []


def _last_fault_s(scenario: Scenario) -> float:
    """When the last time-triggered fault (or its end) is due, in the plant's true time."""
    t = 0.0
    for f in scenario.faults:
        if f.kind != "face_lost":          # place-triggered: it may never come
            t = max(t, f.at_s + (f.duration_s or 0.0))
    return t


def _ended(plant, last_fault_s: float, layer=None):
    """A scenario ends back in X0 after leaving it, or resting (X8/X9/X10, arm still) for
    :data:`REST_S` once every time-triggered fault has come and gone."""
    from ..meal import meal_ended

    return meal_ended(plant, REST_S,
                      quiet=lambda: plant.inner.now() >= last_fault_s and plant.done
                      and (layer is None or layer.done))


def _capacity(plan):
    from ..kinematics import default_arm

    return default_arm().torque_capacity


class _TeeLog:
    """A JSONL log that also keeps its records in memory (the checker reads them)."""

    def __init__(self, log):
        self._log = log
        self.records: list[dict] = []

    def write(self, kind, t, **fields):
        rec = self._log.write(kind, t, **fields)
        self.records.append(rec)
        return rec

    def close(self):
        self._log.close()


def shrink(scenario: Scenario, settings: CampaignSettings, run=run_scenario,
           budget: int = 12) -> tuple[Scenario, dict]:
    """The smallest variant of failing ``scenario`` that still fails, and its result.

    Greedy delta debugging: drop one fault at a time while the scenario still fails,
    then try a cooperative person; at most ``budget`` re-runs.
    """
    best, res = scenario, run(scenario, settings)
    if not res["violations"]:
        return best, res
    tries = 0
    changed = True
    while changed and tries < budget:
        changed = False
        for i in range(len(best.faults)):
            cand = best.with_faults(best.faults[:i] + best.faults[i + 1:])
            tries += 1
            r = run(cand, settings)
            if r["violations"]:
                best, res, changed = cand, r, True
                break
            if tries >= budget:
                break
    if best.behaviour != "cooperative" and tries < budget:
        cand = Scenario(best.seed, best.index, "cooperative", best.seat_m, best.sway_m,
                        best.faults)
        r = run(cand, settings)
        if r["violations"]:
            best, res = cand, r
    return best, res
