"""The one assembly of a meal: net + plant + feeding actions + every pre-run check.

``robobk simulate`` (Drake plant), ``robobk run`` (the firmware over serial or in simavr)
and everything that runs a meal build it here, in two steps:

1. :func:`plan_meal` loads the net, the scenario, the poses, the supervisor configuration,
   the feeding parameters and the safety limits, and runs **every pre-run check** (the
   stand-off outside P12's keep-out sphere, ...).  It needs no plant, so it runs before a
   serial port is opened or a Drake diagram is built: bad input never moves the arm.
2. :func:`assemble` binds a checked plan to a plant (ideal, Drake or serial): the
   :class:`~robobk.feeding.actions.Meal`, its actions and the
   :class:`~robobk.supervisor.Supervisor`.

:func:`meal_ended` is the stop predicate both runners use.

Examples
--------
>>> plan = plan_meal(bites=1)
>>> plan.net.name, plan.scenario.feeding.stand_off_mm, round(plan.spoon_reach_m, 4)
('feeding', 67.0, 0.0238)
>>> from robobk.plants.ideal import IdealPlant
>>> from robobk.sim.perception import SimulatedPerception
>>> a = assemble(plan, IdealPlant(q0=plan.poses["home"]), perception=SimulatedPerception())
>>> a.supervisor.place, a.meal.bites
('X0', 1)
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from petri import Net
from petri.io import load_net

from .config.paths import NET_FILE
from .errors import DataFileError

__all__ = ["MealPlan", "Assembly", "plan_meal", "assemble", "check_stand_off", "meal_ended",
           "RESTING", "NET_FILE"]

#: latched places the robot rests in until a person acts (alarm, pause, no person)
RESTING = ("X8", "X9", "X10")
#: the host watchdog's timeout (safety case H5), on the plant's clock: a supervisor step
#: longer than this posts u8 and, on the firmware, stops the link's heartbeat
HOST_WATCHDOG_S = 0.5


@dataclass(frozen=True)
class MealPlan:
    """Everything a meal needs but the plant: loaded and checked by :func:`plan_meal`."""
    bites: int
    net: Net
    net_file: str
    scenario: object            # robobk.config.scenario.Scenario
    scenario_file: str | None   # None: models/scenario.yaml
    poses: dict
    config: object              # robobk.supervisor.SupervisorConfig
    params: object              # robobk.feeding.actions.FeedingParams
    limits: object              # robobk.safety.SafetyLimits
    spoon_reach_m: float        # the spoon bowl's farthest point from its centre (URDF)
    supervisor_file: str | None = None


def check_stand_off(scenario, limits, reach_m: float, source=None,
                    placement_error_mm: float | None = None) -> None:
    """Refuse a stand-off that lets the spoon bowl into P12's sphere while the spoon waits.

    P12 judges the whole bowl, so its far edge (``reach_m`` beyond the tool frame's
    origin) must stay out of the ``keepout_m`` sphere at the stand-off, even after the
    mouth has moved ``feeding.head_motion_mm`` towards the spoon (the camera does not see
    the face in the last centimetres of the approach, so the hold cannot back off) and the
    mouth was placed ``feeding.placement_error_mm`` too deep (the measured p99 of the
    placement from pixels, plus the calibration's residual; ``None``: the configured value
    of ``models/supervisor.yaml``).

    >>> from dataclasses import replace
    >>> from robobk.config.scenario import default_scenario
    >>> from robobk.safety import SafetyLimits
    >>> sc = default_scenario()
    >>> check_stand_off(sc, SafetyLimits(), 0.0238, placement_error_mm=8.0)  # 64 > 20 + 23.8 + 12 + 8
    >>> still = replace(sc, feeding=replace(sc.feeding, stand_off_mm=50.0, head_motion_mm=0.0))
    >>> check_stand_off(still, SafetyLimits(), 0.0238, placement_error_mm=6.0)  # a still head: 50 mm
    >>> check_stand_off(replace(sc, feeding=replace(sc.feeding, stand_off_mm=58.0)),
    ...                 SafetyLimits(), 0.0238, placement_error_mm=8.0)
    Traceback (most recent call last):
    ...
    robobk.errors.DataFileError: models/scenario.yaml, key feeding.stand_off_mm: expected ...
    """
    f = scenario.feeding
    if placement_error_mm is None:
        from .feeding.actions import load_feeding_params
        placement_error_mm = load_feeding_params().placement_error_mm
    need_m = (limits.keepout_m + reach_m + f.head_motion_mm / 1000.0
              + placement_error_mm / 1000.0)
    if f.stand_off_mm / 1000.0 > need_m:
        return
    raise DataFileError(source or "models/scenario.yaml", "key feeding.stand_off_mm",
                        f"a stand-off beyond P12's keep-out sphere ({limits.keepout_m * 1000:g} mm"
                        f", safety.keepout_m) plus the spoon bowl's reach from its centre "
                        f"({reach_m * 1000:.1f} mm, models/robobk.urdf) plus the head's motion "
                        f"towards the waiting spoon ({f.head_motion_mm:g} mm, "
                        f"feeding.head_motion_mm) plus the placed mouth's error "
                        f"({placement_error_mm:g} mm, feeding.placement_error_mm): more than "
                        f"{need_m * 1000:.1f} mm",
                        f"{f.stand_off_mm:g} mm",
                        hint="the bowl would come inside the sphere while the spoon waits")


def plan_meal(bites: int, scenario=None, net_path=None, supervisor_path=None, *,
              firmware: bool = False, timeout_scale: float = 1.0, profile=None) -> MealPlan:
    """Load a meal's data files and run every pre-run check (see the module notes).

    ``firmware`` marks a meal on the firmware (the same governor as in simulation: the
    firmware's look-ahead planner runs a governed move as one profile under it);
    ``timeout_scale`` stretches every place timeout; ``profile`` (a
    :class:`robobk.profiles.Profile`) sets the person's stand-off, approach speed and speed
    scale in the scenario before every check below runs on it.

    Raises
    ------
    DataFileError
        A malformed file, or a check that fails, naming file and key.
    """
    from .config.crosscheck import check_feeding_geometry, check_supervisor_file
    from .config.urdf import check_spoon_geometry
    from .config.poses import load_poses
    from .config.scenario import default_scenario, load_scenario
    from .feeding.actions import load_feeding_params
    from .safety import load_safety_limits
    from .supervisor import load_config

    net_file = str(net_path or NET_FILE)
    net = load_net(net_file)
    sc = load_scenario(scenario) if scenario is not None else default_scenario()
    config = load_config(supervisor_path)
    if timeout_scale != 1.0:
        config = _scaled_timeouts(net, config, timeout_scale)
    params = load_feeding_params(supervisor_path)
    limits = load_safety_limits(supervisor_path)
    if profile is not None:
        from .profiles.store import apply_to_scenario

        sc = apply_to_scenario(profile, sc, params)
    check_supervisor_file(net, config, params, limits, supervisor_path, net_file)
    from .kinematics.arm import load_arm

    arm = load_arm(sc.path("arm"))
    check_feeding_geometry(sc, params, limits, arm, scenario, supervisor_path)
    reach = check_spoon_geometry(sc, limits, arm, scenario)
    src = profile.source if profile is not None and profile.stand_off_mm is not None else scenario
    check_stand_off(sc, limits, reach, src, params.placement_error_mm)
    from .config.bundle import verify_bundle

    verify_bundle(net, config, limits, net_file=net_file, supervisor_file=supervisor_path)
    poses = load_poses(scenario=sc)
    return MealPlan(bites=bites, net=net, net_file=net_file, scenario=sc,
                    scenario_file=None if scenario is None else str(scenario), poses=poses,
                    config=config, params=params, limits=limits, spoon_reach_m=reach,
                    supervisor_file=None if supervisor_path is None else str(supervisor_path))


@dataclass
class Assembly:
    """A checked plan bound to a plant: the meal and the supervisor that runs it."""
    plan: MealPlan
    plant: object
    meal: object        # robobk.feeding.actions.Meal
    supervisor: object  # robobk.supervisor.Supervisor
    trail: list         # [(t, place)] each time the place changed
    timeouts: list = field(default_factory=list)   # [(t, place, after_s)] place timeouts that fired


def assemble(plan: MealPlan, plant, log=None, meta=None, twin=None, actions=None,
             perception=None) -> Assembly:
    """Bind ``plan`` to ``plant``; the supervisor starts in the net's initial place.

    ``twin`` (a Drake plant following a real one) or a plant that has ``observe_place``
    is told the supervisor's place at every change (the simulated person watches it).
    ``actions(feeding_actions, meal)``, when given, returns the action table to bind
    (the panel adds its open-mouth variants this way).  ``perception`` answers the
    actions' ``face(frame, q)`` and ``food(frame, q)``
    (:class:`robobk.vision.perception.CameraPerception` on pixels, or the simulated sensor
    of :mod:`robobk.sim.perception` chosen for a simulation): required, there is no default.
    """
    from .feeding.actions import Meal, feeding_actions
    from .supervisor import MemoryLog, Supervisor, Watchdog

    meal = Meal(bites=plan.bites, poses=plan.poses, scenario=plan.scenario, params=plan.params,
                arm=getattr(plant, "arm", None), spoon_reach_m=plan.spoon_reach_m,
                perception=perception)
    table = feeding_actions(meal)
    if actions is not None:
        table = actions(table, meal)
    sup = Supervisor(plan.net, plant, table, plan.config,
                     log if log is not None else MemoryLog(), meta or {})
    # H5: every runner's loop kicks the host watchdog (started at its first step); on the
    # firmware the link's heartbeat beats only while the loop is alive
    sup.watchdog = Watchdog(sup, HOST_WATCHDOG_S, clock=plant.now)
    bind = getattr(plant, "bind_watchdog", None)
    if bind is not None:
        bind(sup.watchdog)
    trail = [(0.0, sup.place)]
    watcher = twin if twin is not None else plant
    observe = getattr(watcher, "observe_place", None)

    timeouts = []

    def on_change(kind, rec):
        ev = rec.get("event") or {}
        src = str(ev.get("source", ""))
        if kind == "fire" and src.startswith("timeout:"):
            timeouts.append((round(rec["t"], 3), src.split(":", 1)[1],
                             (ev.get("data") or {}).get("after_s")))
        if observe is not None:
            observe(sup.place)
        if sup.place != trail[-1][1]:
            trail.append((sup.now(), sup.place))

    sup.add_listener(on_change)
    if observe is not None:
        observe(sup.place)
    return Assembly(plan, plant, meal, sup, trail, timeouts)


#: plant events that say why a meal stopped short
FAULT_EVENTS = ("stall", "limit", "collision", "link_lost", "camera_lost", "estop_pressed",
                "safety_violation", "fault", "controller_reset")


def outcome(a: Assembly, violations=()) -> dict:
    """The meal's verdict: ``ok`` only when every requested bite was delivered, the net ended
    at home (the initial place) and no runtime safety property failed; ``why`` says what
    happened, naming each place that timed out and each fault (``robobk run`` and
    ``robobk simulate`` exit 0 only when ``ok``)."""
    sup, meal = a.supervisor, a.meal
    home = a.trail[0][1]
    requested, delivered = a.plan.bites, meal.bites_delivered
    ok = delivered >= requested and sup.place == home and not violations
    why = [f"{delivered} of {requested} bites delivered", f"ended in {sup.place}"
           + ("" if sup.place == home else f", not at home ({home})")]
    why += [f"{place} timed out after {after:g} s (t={t} s)" if after is not None
            else f"{place} timed out (t={t} s)" for t, place, after in a.timeouts]
    for ev in sup.plant_events:
        if ev.name in FAULT_EVENTS:
            detail = ", ".join(f"{k}={v}" for k, v in dict(ev.data).items() if k != "message")
            why.append(f"{ev.name} at t={ev.time:.2f} s" + (f" ({detail})" if detail else ""))
    why += [f"{v['property']} violated at t={v['t']} s in {v['place']}: {v['message']}"
            for v in violations]
    if sup.halted:
        why.append("the supervisor halted (a broken invariant forced the emergency marking)")
    return {"ok": bool(ok), "why": "; ".join(why)}


def meal_ended(plant, rest_s: float = 2.0, person=None, wait_timers: bool = False,
               quiet=None):
    """The stop predicate of a meal run: back in X0 after leaving it, arm still; or resting
    (X8/X9/X10, arm still) for ``rest_s`` with nothing left to happen — with ``person``
    (a simulated person) nothing left in its script, with ``wait_timers`` no timer pending,
    with ``quiet`` (a callable) ``quiet()`` true.
    """
    state = {"left_x0": False, "rest_since": None}

    def until(s):
        place = s.place
        if place != "X0":
            state["left_x0"] = True
        moving = plant.joint_state().moving
        if place == "X0" and state["left_x0"] and not moving:
            return True
        if (place in RESTING and not moving and not (wait_timers and s._timers)
                and not (person is not None and _person_pending(person))
                and (quiet is None or quiet())):
            if state["rest_since"] is None:
                state["rest_since"] = s.now()
            return s.now() - state["rest_since"] >= rest_s
        state["rest_since"] = None
        return False

    return until


def _person_pending(person) -> bool:
    """The person still has something to do (a behaviour to start, or one to end)."""
    return (len(person._done) < len(person.script.behaviours) or person._face_back_at is not None
            or person._back_at is not None)


def _scaled_timeouts(net, config, factor):
    """``config`` with every place timeout (the net's or the config's) times ``factor``."""
    from .supervisor import TimeoutSpec

    out = dict(config.timeouts)
    for name in net.place_names:
        spec = out.get(name)
        if spec is None:
            to = net.place(name).timeout
            spec = TimeoutSpec(to.seconds, to.signal) if to is not None else None
        if spec is not None:
            out[name] = TimeoutSpec(spec.seconds * factor, spec.signal)
    return replace(config, timeouts=out)
