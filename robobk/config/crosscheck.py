"""Cross-checks of the supervisor file (``models/supervisor.yaml``) against the net.

Each section is validated on its own by its model (types, finite numbers, ranges no
weaker than the verified envelope); what only the net can tell is checked here, before
any plant exists: every place and signal the file names exists in the net, the fault
events (the e-stop first) map to the net's emergency signal, P10's place is the one the
emergency transitions lead to, P11 judges at least the places the verification assumed,
and the speed governor's zone and speeds stay inside P12's.

Examples
--------
>>> from petri.io import load_net
>>> from robobk.config.paths import NET_FILE
>>> from robobk.feeding.actions import FeedingParams
>>> from robobk.safety import SafetyLimits
>>> from robobk.supervisor import SupervisorConfig
>>> net = load_net(NET_FILE)
>>> check_supervisor_file(net, SupervisorConfig(), FeedingParams(), SafetyLimits())
>>> check_supervisor_file(net, SupervisorConfig(event_signals={"estop_pressed": "u99"}),
...                       FeedingParams(), SafetyLimits())   # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robobk.errors.DataFileError: models/supervisor.yaml, line ... (supervisor.event_signals.estop_pressed): expected the emergency signal 'u8' (a fault must stop the robot), found 'u99'
"""

from __future__ import annotations

from petri.limits import excerpt

from ..errors import DataFileError

__all__ = ["check_supervisor_file", "check_person_script", "check_feeding_geometry", "net_signals",
           "FAULT_EVENTS", "EVENT_CLASSES"]

#: Plant events that must stop the robot: each maps to the net's emergency signal.
FAULT_EVENTS = ("estop_pressed", "stall", "limit", "collision", "link_lost", "camera_lost",
                "safety_violation")


#: The class of every plant event, and what the safety case lets each map to: a fault stops
#: the robot (the emergency signal), a pause or hold button pauses, the e-stop's release
#: releases, start/resume confirms; a controller reset is followed by ``link_lost`` (a fault),
#: so it may be ignored or stop; the move and bite events are the actions' own (an action
#: reacts to them), so no net signal: ``move_done`` posting ``u5`` would end the approach
#: wherever the arm stopped.
EVENT_CLASSES = {
    **{ev: "emergency" for ev in FAULT_EVENTS}, "fault": "emergency",
    "controller_reset": "emergency or ignored",
    "pause_requested": "pause", "hold_pressed": "pause",
    "estop_released": "release",
    "start_requested": "confirm", "resume_pressed": "confirm",
    **{ev: "ignored" for ev in ("move_done", "move_stopped", "move_cancelled", "move_rejected",
                                 "bite_taken")},
}

_CLASS_TEXT = {
    "emergency": "the emergency signal {emergency!r} (a fault must stop the robot)",
    "emergency or ignored": "the emergency signal {emergency!r} or '' (ignored: the plant "
                            "reports link_lost after a reset)",
    "pause": "the pause signal {pause!r} (its transitions lead to the hold place {hold})",
    "release": "the release signal {release!r} (the only way out of the e-stop place {estop})",
    "confirm": "the confirm/start signal {confirm!r} (out of the hold place {hold}, and the start)",
    "ignored": "'' (an action's own event, never a net signal)",
}


def net_signals(net, estop_place: str) -> dict:
    """The net's signals by role, derived from its structure and P10's ``estop_place``.

    ``emergency``: the one label whose transitions lead straight to the e-stop place from
    every other place (P2); ``release``: the label out of the e-stop place, to the ``hold``
    place; ``confirm``: the label out of the hold place; ``pause``: the label into the hold
    place from elsewhere.  A role the net lacks is ``None``.

    >>> from petri.io import load_net
    >>> from robobk.config.paths import NET_FILE
    >>> r = net_signals(load_net(NET_FILE), "X8")
    >>> r["emergency"], r["release"], r["hold"], r["confirm"], r["pause"]
    ('u8', 'u9', 'X9', 'u1', 'u10')
    """
    # the states: the places with an action; the others (the feeding net's from_X*) are
    # memories, read through the transitions' arcs but no state of their own
    states = {p.name for p in net.places if p.action is not None} or set(net.place_names)
    states.add(estop_place)

    def ins(t):
        return [(p, w) for p, w in t.inputs if p in states]

    def outs(t):
        return [(p, w) for p, w in t.outputs if p in states]

    def single(t):
        return len(ins(t)) == 1 and ins(t)[0][1] == 1 and len(outs(t)) == 1

    others = [p for p in net.place_names if p != estop_place and p in states]
    into = {}
    for t in net.transitions:
        if single(t) and outs(t)[0][0] == estop_place:
            into.setdefault(t.label, set()).add(ins(t)[0][0])
    ems = [lab for lab, src in into.items() if lab is not None and set(others) <= src]
    em = ems[0] if len(ems) == 1 else None
    out = {"emergency": em, "estop": estop_place, "release": None, "hold": None,
           "confirm": None, "pause": None}
    released = [t for t in net.transitions
                if single(t) and ins(t)[0][0] == estop_place and t.label != em]
    rel = {(t.label, outs(t)[0][0]) for t in released}
    if len(rel) == 1:
        out["release"], out["hold"] = next(iter(rel))
        hold = out["hold"]
        # what the release leaves marked (the hold place and its memory): the confirmation
        # is the label out of the hold place that those tokens enable
        after = {p for t in released for p, _ in t.outputs}
        conf = {t.label for t in net.transitions
                if single(t) and ins(t)[0][0] == hold and t.label not in (em, out["release"])
                and outs(t)[0][0] != hold and {p for p, _ in t.inputs} <= after}
        pause = {t.label for t in net.transitions
                 if single(t) and outs(t)[0][0] == hold and ins(t)[0][0] not in (hold, estop_place)
                 and t.label != em}
        out["confirm"] = next(iter(conf)) if len(conf) == 1 else None
        out["pause"] = next(iter(pause)) if len(pause) == 1 else None
    return out


def _binding_rules(net, config, roles, fail, net_file):
    """Every place's action is a known feeding action, allowed in that place."""
    from ..feeding.actions import ACTION_PLACES, MOTION_ACTIONS

    for p in net.places:
        name = config.bindings.get(p.name, p.action)
        if name is None:
            continue
        key = ("supervisor", "bindings", p.name)
        if name not in ACTION_PLACES:
            msg = (f"a feeding action ({_few(sorted(ACTION_PLACES), 20)}; strict_bindings does "
                   "not let a place run nothing)")
            if p.name in config.bindings:
                fail(key, msg, excerpt(name))
            raise DataFileError(net_file, f"place {p.name} (action)", msg, excerpt(name))
        allowed = ACTION_PLACES[name]
        if p.name not in allowed:
            why = ""
            if name in MOTION_ACTIONS and p.name in (roles["estop"], roles["hold"]):
                why = f" (P8, P10: nothing moves in the e-stop place {roles['estop']} or the hold place {roles['hold']})"
            elif name in MOTION_ACTIONS and net.initial_marking[net.place_index[p.name]]:
                why = " (the home place rests: only park, the move home, runs there)"
            elif name == "approach_mouth":
                why = " (the approach runs only in X5, where P5 puts it after a scoop)"
            expected = f"{name} only in {', '.join(allowed)}{why}"
            if p.name in config.bindings:
                fail(key, expected, f"{name} in {p.name}")
            raise DataFileError(net_file, f"place {p.name} (action)", expected, f"{name} in {p.name}")


def check_supervisor_file(net, config, params, limits, source=None, net_file=None) -> None:
    """Raise :class:`DataFileError` (file, line, key, expected, found) at the first mismatch.

    ``source`` is the supervisor file (``None``: ``models/supervisor.yaml``).
    """
    doc = _doc(source)

    def fail(key, expected, found):
        line = doc.line(key) if doc is not None else None
        where = (f"line {line} ({'.'.join(map(str, key))})" if line is not None
                 else "key " + ".".join(map(str, key)))
        raise DataFileError(str(source) if source else "models/supervisor.yaml", where, expected, found)

    places, labels = set(net.place_names), set(net.labels)
    em = config.emergency_label
    if em not in labels:
        fail(("supervisor", "emergency_label"), "a signal label of the net "
             f"({_few(net.labels)})", excerpt(em))
    roles = net_signals(net, limits.estop_place)
    if roles["emergency"] is not None and roles["emergency"] != em:
        fail(("supervisor", "emergency_label"),
             f"the signal whose transitions reach the e-stop place {limits.estop_place} "
             f"(safety.estop_place) from every other place (P2: {roles['emergency']!r})",
             excerpt(em))
    stops = {p for t in net.transitions_labelled(em) for p, _ in t.outputs}
    if limits.estop_place not in stops:
        fail(("safety", "estop_place"), f"the place the emergency signal {em!r} leads to "
             f"({_few(sorted(stops))})", excerpt(limits.estop_place))
    nf = str(net_file or "models/feeding.net.yaml")
    if roles["emergency"] is None:
        elsewhere = [(q, r) for q in net.place_names
                     for r in [net_signals(net, q)["emergency"]] if r is not None]
        if elsewhere:
            q, r = elsewhere[0]
            fail(("safety", "estop_place"), f"the place one signal reaches from every other "
                 f"place (P2: {q}, by {r!r}, with supervisor.emergency_label {r!r})",
                 excerpt(limits.estop_place))
        reached = {t.inputs[0][0] for t in net.transitions_labelled(em)
                   if len(t.inputs) == 1 and (limits.estop_place, 1) in t.outputs}
        acting = {p.name for p in net.places if p.action is not None} or set(net.place_names)
        missing = [p for p in net.place_names
                   if p != limits.estop_place and p not in reached and p in acting]
        raise DataFileError(nf, f"signal {em}", f"a transition {em} to the e-stop place "
                            f"{limits.estop_place} from every other place (P2: the e-stop "
                            "always available)", "none from " + ", ".join(missing))
    why = {"release": f"one signal out of the e-stop place {limits.estop_place}, to one place "
                      "(P3: the e-stop is latched until a release, then a confirm)",
           "confirm": "one signal out of the hold place (P3)",
           "pause": "one signal into the hold place from the working places (P7)"}
    for role in ("release", "confirm", "pause"):
        if roles[role] is None:
            raise DataFileError(nf, None, f"a net with {why[role]}", "none or several")
    from ..plants.base import EVENT_NAMES

    for ev, cls in EVENT_CLASSES.items():
        got = config.event_signals.get(ev, "")
        want = {"emergency": {em}, "emergency or ignored": {em, ""}, "pause": {roles["pause"]},
                "release": {roles["release"]}, "confirm": {roles["confirm"]}, "ignored": {""}}[cls]
        if got not in want:
            fail(("supervisor", "event_signals", ev), _CLASS_TEXT[cls].format(**roles),
                 excerpt(got) if got else "'' (the event ignored)")
    for ev, sig in config.event_signals.items():
        if ev not in EVENT_NAMES:
            fail(("supervisor", "event_signals", ev), "a plant event name "
                 f"({_few(sorted(EVENT_NAMES), 30)})", excerpt(ev))
        if ev not in EVENT_CLASSES:
            fail(("supervisor", "event_signals", ev), "'' (the safety case gives this event no "
                 "class: robobk.config.crosscheck.EVENT_CLASSES)", excerpt(sig))
        if sig not in labels:
            fail(("supervisor", "event_signals", ev), f"a signal label of the net ({_few(net.labels)})",
                 excerpt(sig))
    for place, spec in config.timeouts.items():
        if place not in places:
            fail(("supervisor", "timeouts", place), f"a place of the net ({_few(net.place_names)})",
                 excerpt(place))
        if spec.signal not in labels:
            fail(("supervisor", "timeouts", place, "signal"), "a signal label of the net",
                 excerpt(spec.signal))
        if not any(t.label == spec.signal and (place, 1) in t.inputs for t in net.transitions):
            fail(("supervisor", "timeouts", place, "signal"),
                 f"a signal the net takes in {place} (a timeout that can never fire leaves the "
                 "place waiting for ever)", excerpt(spec.signal))
    for place in config.bindings:
        if place not in places:
            fail(("supervisor", "bindings", place), f"a place of the net ({_few(net.place_names)})",
                 excerpt(place))
    _binding_rules(net, config, roles, fail, str(net_file or "the net"))
    if not config.check_invariants:
        fail(("supervisor", "check_invariants"), "true (a marking that breaks the net's "
             "P-invariant forces the e-stop: the safety case's supervisor layer)", "false")
    bound = limits.estop_bound_s / 2
    if config.period_s > bound + 1e-12:
        fail(("supervisor", "period_s"),
             f"at most half of P10's bound (safety.estop_bound_s = {limits.estop_bound_s:g} s: "
             f"an e-stop waits up to one period to be handled, the plant needs the rest to stop): "
             f"at most {bound:g} s", f"{config.period_s:g} s")
    for p in limits.level_places:
        if p not in places:
            fail(("safety", "level_places"), f"places of the net ({_few(net.place_names)})", excerpt(p))
    from ..safety import SafetyLimits

    verified = [p for p in SafetyLimits().level_places if p in places]
    missing = [p for p in verified if p not in limits.level_places]
    if missing:
        fail(("safety", "level_places"), "at least the places the verification assumed ("
             + ", ".join(verified) + ")", "a list without " + ", ".join(missing))
    if params.near_face_m < limits.near_face_m:
        fail(("feeding", "near_face_m"), f"a governed zone covering P12's (at least "
             f"safety.near_face_m = {limits.near_face_m} m)", f"{params.near_face_m} m")
    for key in ("near_face_speed_mps",):
        v = getattr(params, key)
        if v > limits.max_speed_near_face_mps:
            fail(("feeding", key), f"a governed speed within P12's limit (at most "
                 f"safety.max_speed_near_face_mps = {limits.max_speed_near_face_mps} m/s)", f"{v} m/s")
    from ..safety import VERIFIED_BLIND_APPROACH_S

    blind = params.approach_lost_checks * params.ibvs_period_s
    if blind > VERIFIED_BLIND_APPROACH_S + 1e-9:
        fail(("feeding", "approach_lost_checks"),
             f"checks x feeding.ibvs_period_s ({params.ibvs_period_s:g} s) of at most "
             f"{VERIFIED_BLIND_APPROACH_S:g} s approaching without the face (the verified "
             "envelope: docs/configuration.md)", f"{params.approach_lost_checks} checks, {blind:g} s")


def check_feeding_geometry(scenario, params, limits, arm, scenario_file=None,
                           supervisor_file=None) -> None:
    """The approach and the waypoint within what was verified (run before any plant exists).

    ``scenario.feeding``: the head's motion towards the waiting spoon at least the verified
    12 mm (safety case H1), the approach direction within
    :data:`robobk.safety.VERIFIED_APPROACH_CONE_DEG` of the verified one (the mouth is
    approached from in front, never through the head or from above), the spoon's pitch on the
    approach within P11's ``pitch_tol_deg``; ``feeding.via_deg`` (supervisor file) inside the
    arm's joint limits.
    """
    import math

    import numpy as np

    from ..safety import (VERIFIED_APPROACH_CONE_DEG, VERIFIED_APPROACH_DIRECTION,
                          VERIFIED_HEAD_MOTION_MM)

    sc_file = str(scenario_file or "models/scenario.yaml")
    f = scenario.feeding
    if f.head_motion_mm < VERIFIED_HEAD_MOTION_MM:
        raise DataFileError(sc_file, "key feeding.head_motion_mm",
                            f"at least {VERIFIED_HEAD_MOTION_MM:g} mm (the head's sway towards the "
                            "waiting spoon the stand-off was verified with: safety case H1)",
                            f"{f.head_motion_mm:g} mm")
    u = np.asarray(f.approach_direction, float)
    v = np.asarray(VERIFIED_APPROACH_DIRECTION, float)
    ang = math.degrees(math.acos(max(-1.0, min(1.0, float(u @ v / np.linalg.norm(u) / np.linalg.norm(v))))))
    if ang > VERIFIED_APPROACH_CONE_DEG:
        raise DataFileError(sc_file, "key feeding.approach_direction",
                            f"a direction within {VERIFIED_APPROACH_CONE_DEG:g} deg of the verified "
                            f"{list(VERIFIED_APPROACH_DIRECTION)} (from in front of the face; P12 "
                            "and the campaign were measured along it)",
                            f"{list(f.approach_direction)}, {ang:.0f} deg off")
    if not abs(f.pitch_deg) <= limits.pitch_tol_deg:
        raise DataFileError(sc_file, "key feeding.pitch_deg",
                            f"a spoon pitch within P11's +-{limits.pitch_tol_deg:g} deg "
                            "(safety.pitch_tol_deg: the approach, X5, is a level place)",
                            f"{f.pitch_deg:g} deg")
    via = np.radians(params.via_deg)
    lo, hi = arm.lower, arm.upper
    for i, (q, a, b) in enumerate(zip(via, lo, hi)):
        if not a <= q <= b:
            raise DataFileError(str(supervisor_file or "models/supervisor.yaml"),
                                f"key feeding.via_deg.{i}",
                                f"J{i + 1} within its limits {math.degrees(a):g}..{math.degrees(b):g} deg "
                                "(the arm file)", f"{params.via_deg[i]:g} deg")


def check_person_script(net, script, source=None) -> None:
    """Every place a person script's triggers name exists in the net (a typo never fires)."""
    from ..sim.person import PERSON_FILE, person_file
    from .schema import load_data_yaml

    bad = [(("person", "behaviours", i, "when", "place"), b.when.place)
           for i, b in enumerate(script.behaviours)
           if b.when.place is not None and b.when.place not in net.place_index]
    cue = script.open_mouth_for_bite
    if cue is not None and cue.place not in net.place_index:
        bad.append((("person", "open_mouth_for_bite", "place"), cue.place))
    if not bad:
        return
    key, place = bad[0]
    path = person_file(source) if source is not None else PERSON_FILE
    try:
        line = load_data_yaml(path).line(key)
    except DataFileError:
        line = None
    dotted = ".".join(map(str, key))
    where = f"line {line} ({dotted})" if line else f"key {dotted}"
    raise DataFileError(str(path), where, f"a place of the net ({_few(net.place_names)})",
                        excerpt(place))


def _doc(source):
    from .paths import SUPERVISOR_FILE
    from .schema import load_data_yaml

    try:
        return load_data_yaml(source or SUPERVISOR_FILE)
    except DataFileError:
        return None


def _few(names, n: int = 12) -> str:
    names = list(names)
    return ", ".join(names[:n]) + (" …" if len(names) > n else "")
