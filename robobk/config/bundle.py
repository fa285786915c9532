"""The model checked is the one that runs: the net composed with the plant and the faults as
the supervisor configuration binds them.

``models/plant.net.yaml`` and ``models/faults.net.yaml`` describe the plant and the faults in
the net's own signals, as the shipped configuration maps them.  :func:`bound_model` rebuilds
that composition from an *actual* configuration before it is checked:

- every reaction of the faults net (a transition out of a pending-fault place) is relabelled
  with the signal the configuration maps that fault's plant event to (``camera_lost``,
  ``link_lost``, ``stall``; an event mapped to ``''`` loses its reaction), and the signals a
  handled fault still allows (the emergency, the release, the confirm) with theirs;
- every other fault event the safety case classes as a fault (``estop_pressed``, ``limit``,
  ``collision``, ``safety_violation``, the controller's ``fault``) is added as a fault that
  may occur at any time, with its configured reaction;
- the plant's drives-off transitions fire on the configuration's emergency label (the
  supervisor disables the drives when it fires that label);
- each place's configured timeout is a signal the place may receive (as the net's own are).

The properties are ``models/composed.properties.yaml`` (P1–P9) plus one made for the bound
model, **P9e**: every pending fault reaches the e-stop place (``safety.estop_place``) on every
path.  :func:`verify_bundle` checks it all before any motion (``plan_meal``: ``simulate``,
``run``, ``serve`` and the campaign), in about 0.2 s for the shipped files (322
markings), once per process for each bundle's content.

Examples
--------
>>> from petri.io import load_net
>>> from robobk.config.paths import NET_FILE
>>> from robobk.safety import SafetyLimits
>>> from robobk.supervisor import SupervisorConfig
>>> net = load_net(NET_FILE)
>>> verify_bundle(net, SupervisorConfig(), SafetyLimits())["P9e"]
True
>>> bad = SupervisorConfig(event_signals={"camera_lost": "u10"})
>>> verify_bundle(net, bad, SafetyLimits())          # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robobk.errors.DataFileError: models/supervisor.yaml, key supervisor.event_signals: expected the bundle (net + supervisor configuration) to keep P2 ...
"""

from __future__ import annotations

import hashlib
import json

from ..errors import DataFileError
from .paths import MODELS_DIR

__all__ = ["bound_model", "verify_bundle", "bundle_digest", "PLANT_FILE", "FAULTS_FILE",
           "COMPOSED_PROPERTIES"]

PLANT_FILE = MODELS_DIR / "plant.net.yaml"
FAULTS_FILE = MODELS_DIR / "faults.net.yaml"
COMPOSED_PROPERTIES = MODELS_DIR / "composed.properties.yaml"

#: The faults net's pending-fault places and the plant event each stands for.
FAULT_PLACE_EVENTS = {"camera_lost": "camera_lost", "link_lost": "link_lost",
                      "motor_stalled": "stall"}
#: Fault events the faults file does not model, added by :func:`bound_model`.
EXTRA_FAULTS = ("estop_pressed", "limit", "collision", "safety_violation", "fault")
#: The bound model's e-stop property (P9e).
P9E_TEXT = "Every fault reaches the e-stop place on every path (the configuration's mapping)."


def _relabel(net, mapping):
    """``net`` with labels renamed by ``mapping`` (``None``: the transition dropped)."""
    from petri.net import Transition

    trs = []
    for t in net.transitions:
        lab = mapping(t)
        if lab is False:
            continue
        trs.append(t if lab == t.label else Transition(
            t.name, label=lab, inputs=dict(t.inputs), outputs=dict(t.outputs),
            inhibitors=dict(t.inhibitors), description=t.description))
    return net.replace(transitions=trs)


def bound_model(net, config, limits, plant=None, faults=None):
    """``(model, fault_places)``: net ⊗ plant ⊗ faults bound to ``config`` (module notes)."""
    from petri.compose import product, with_initial
    from petri.io import load_net
    from petri.net import Place, Transition

    from .crosscheck import net_signals

    roles = net_signals(net, limits.estop_place)
    em_file = roles["emergency"] or config.emergency_label
    sig = config.event_signals
    role_event = {roles["release"]: "estop_released", roles["confirm"]: "start_requested"}
    plant = plant if plant is not None else load_net(PLANT_FILE)
    faults = faults if faults is not None else load_net(FAULTS_FILE)

    # the supervisor turns the drives off when it fires its emergency label
    plant = _relabel(plant, lambda t: config.emergency_label if t.label == em_file else t.label)

    pending = set(FAULT_PLACE_EVENTS)
    handled = {p for t in faults.transitions for p, _ in t.outputs
               if any(i in pending for i, _ in t.inputs)}

    def fault_label(t):
        src = [p for p, _ in t.inputs]
        if len(src) == 1 and src[0] in pending:                      # a reaction
            return sig.get(FAULT_PLACE_EVENTS[src[0]], "") or False
        if len(src) == 1 and src[0] in handled:                      # what a handled fault allows
            if t.label == em_file:
                return config.emergency_label
            if t.label in role_event:
                return sig.get(role_event[t.label], "") or False
        return t.label

    faults = _relabel(faults, fault_label)
    free = next((p for t in faults.transitions if t.outputs and t.outputs[0][0] in pending
                 for p, _ in t.inputs), "fault_free")
    done = next(iter(handled), "fault_handled")
    places, trs = list(faults.places), list(faults.transitions)
    guards = list(plant.transitions)
    extra = []
    for ev in EXTRA_FAULTS:
        p = f"fault_{ev}"
        extra.append(p)
        places.append(Place(p, description=f"{ev} pending"))
        trs.append(Transition(f"{ev}_occurs", label=f"{ev}_occurs", inputs=[free], outputs=[p]))
        if sig.get(ev):
            trs.append(Transition(f"react_{ev}", label=sig[ev], inputs=[p], outputs=[done]))
        if "drives_enabled" in plant.place_index:        # as the file's faults: while powered
            guards.append(Transition(f"{ev}_guard", label=f"{ev}_occurs",
                                     inputs=["drives_enabled"], outputs=["drives_enabled"]))
    faults = faults.replace(places=places, transitions=trs)
    plant = plant.replace(transitions=guards)
    # a configured timeout is one more signal its place may receive: let the faults net allow it
    have = {t.label for t in faults.transitions if free in [p for p, _ in t.inputs]}
    for place, spec in sorted(config.timeouts.items()):
        if spec.signal not in have:
            have.add(spec.signal)
            faults = faults.replace(transitions=list(faults.transitions) + [Transition(
                f"ok_timeout_{place}", label=spec.signal, inputs=[free], outputs=[free])])
    model = product(net, plant, faults)
    if "bowl" in model.place_index:
        model = with_initial(model, {"bowl": 1})
    return model, sorted(pending) + extra


def bundle_digest(net, config, limits) -> str:
    """A content hash of what a run executes: the net's structure, the configuration, the limits."""
    from .schema import to_data

    data = {"net": [(t.name, t.label, list(t.inputs), list(t.outputs), list(t.inhibitors))
                    for t in net.transitions],
            "places": [(p.name, p.action, None if p.timeout is None else
                        (p.timeout.seconds, p.timeout.signal)) for p in net.places],
            "initial": list(net.initial_marking),
            "config": to_data(config), "limits": to_data(limits),
            "models": [f.read_bytes().hex() for f in (PLANT_FILE, FAULTS_FILE, COMPOSED_PROPERTIES)]}
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


_CACHE: dict = {}


def _graph(model, max_states: int = 200_000):
    """The reachability graph of a small model, explored in plain Python.

    ``petri.fast`` and the compiled CTL kernels load numpy, numba and scipy (seconds); for
    the bound model's 322 markings the plain graph of :mod:`petri.plaingraph` takes
    milliseconds and :func:`petri.ctl.check` checks it without numpy.
    """
    from petri.plaingraph import plain_graph

    g = plain_graph(model, max_states)
    if g is None:  # too large, or unbounded: the explicit search names which
        from petri.errors import StateSpaceLimit
        from petri.statespace import explore

        explore(model, max_states)
        raise StateSpaceLimit(max_states, max_states + 1)
    return g


def _verdicts(digest, net, config, limits):
    if digest in _CACHE:
        return _CACHE[digest]
    if len(_CACHE) > 16:
        _CACHE.clear()
    from petri.ctlparse import parse
    from petri.ctl import check
    from petri.properties import load_properties

    model, faults = bound_model(net, config, limits)
    props = load_properties(COMPOSED_PROPERTIES, model)
    g = _graph(model)
    out = {}
    for p in props.properties:
        r = check(g, p.tree)
        out[p.id] = (r.holds, p.text, list(r.trace or ()))
    f = parse(f"AG (({' | '.join(faults)}) -> AF {limits.estop_place})", model)
    r = check(g, f)
    out["P9e"] = (r.holds, P9E_TEXT, list(r.trace or ()))
    _CACHE[digest] = out
    return out


def verify_bundle(net, config, limits, net_file=None, supervisor_file=None) -> dict:
    """Model-check the bound model (:func:`bound_model`); ``{property: True}`` when all hold.

    Raises
    ------
    DataFileError
        Naming the first property that fails, its counterexample, and the file and key
        that decide it (the net's structure for P1–P7, the configuration's
        ``event_signals``/``emergency_label`` for P8–P9e).
    """
    from petri.errors import PetriError

    try:
        res = _verdicts(bundle_digest(net, config, limits), net, config, limits)
    except DataFileError:
        raise
    except PetriError as exc:
        raise DataFileError(str(net_file or "models/feeding.net.yaml"), None,
                            "a net the verified properties (models/composed.properties.yaml) "
                            "apply to", str(exc)) from None
    failing = [pid for pid, (holds, _, _) in res.items() if not holds]
    if not failing:
        return {pid: True for pid in res}
    from ..supervisor import SupervisorConfig

    plain = SupervisorConfig()
    ref = _verdicts(bundle_digest(net, plain, limits), net, plain, limits)
    # a property the net keeps under the verified mapping fails because of the configuration
    blame_config = [pid for pid in failing if ref[pid][0]]
    pid = (blame_config or failing)[0]
    _, text, trace = res[pid]
    cex = " ".join(trace) or "(the initial marking)"
    if blame_config:
        where = (str(supervisor_file or "models/supervisor.yaml"),
                 "key supervisor.emergency_label" if config.emergency_label != plain.emergency_label
                 else "key supervisor.event_signals")
    else:
        where = (str(net_file or "models/feeding.net.yaml"), None)
    raise DataFileError(where[0], where[1],
                        f"the bundle (net + supervisor configuration) to keep {pid} "
                        f"({text.strip()})", f"{pid} fails: counterexample {cex}",
                        hint="the model checked is the one that runs (docs/verification.md)")
