"""``robobk verify NET``: model-check a net against its properties and write a report.

Exit status: 0 every property holds (and the cross-check agrees), 1 a
property fails or the cross-check disagrees, 2 bad input, 3 the state limit
was reached.  ``robobk verify model`` is the deprecated spelling of ``robobk verify-model``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from petri import limits as L
from petri.errors import NetFileError

from ..argtypes import integer

EXIT_LIMIT = 3


def register(sub):
    p = sub.add_parser("verify", help="model-check a net (YAML or PNML) against CTL properties; "
                                      "write report.html/.md/.json",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("net", help="net file (.yaml or .pnml); 'model' is the deprecated spelling of "
                                "robobk verify-model")
    p.add_argument("--properties", metavar="FILE",
                   help="property file (default: NAME.properties.yaml beside the net)")
    p.add_argument("--compose", metavar="NET", action="append", default=[],
                   help="compose with this net on shared signal labels (repeatable)")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="with --compose: the supervisor configuration whose event mapping and "
                        "emergency label bind the plant and fault nets (default "
                        "models/supervisor.yaml); for timed properties: the configuration whose "
                        "timeouts and period time the net (default: the property file's "
                        "timing.config)")
    p.add_argument("--portions", type=integer(0, L.MAX_TOKENS), metavar="K",
                   help="initial tokens of place 'bowl' (the composed model's k portions)")
    p.add_argument("--initial", metavar="PLACE=K", action="append", default=[],
                   help="override a place's initial tokens (repeatable)")
    p.add_argument("--out", metavar="DIR", default="verification-report",
                   help="report directory (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="also print report.json on stdout")
    p.add_argument("--cross-check", choices=["spin"], help="compare state count and deadlock "
                                                            "verdict with SPIN")
    p.add_argument("--max-states", type=integer(1), default=5_000_000, metavar="N",
                   help="stop after N reachable markings (default: %(default)s)")
    p.add_argument("--progress", action="store_true", help="progress line on stderr")
    p.add_argument("--engine", choices=("auto", "plain", "compiled"), default="auto",
                   help="reachability graph: plain Python, compiled (numba), or auto: plain up "
                        "to 20,000 states, then compiled (default: %(default)s; same report)")
    p.set_defaults(func=run)


def _default_properties(net_path: Path) -> Path | None:
    name = net_path.name
    for suffix in (".net.yaml", ".net.yml", ".yaml", ".yml", ".pnml", ".xml"):
        if name.endswith(suffix):
            cand = net_path.with_name(name[: -len(suffix)] + ".properties.yaml")
            return cand if cand.exists() else None
    return None


def _bound(parts, config_path):
    """The feeding net ⊗ plant ⊗ faults bound to the supervisor configuration (the model that
    runs: robobk.config.bundle), or ``None`` when ``parts`` are other nets."""
    if [p.name for p in parts] != ["feeding", "plant", "faults"]:
        return None
    from ..config.bundle import bound_model
    from ..safety import load_safety_limits
    from ..supervisor import load_config

    config, limits = load_config(config_path), load_safety_limits(config_path)
    model, _ = bound_model(parts[0], config, limits, plant=parts[1], faults=parts[2])
    return model


def _model(args) -> int:
    from .verify_model import run as verify_model

    print("robobk verify model: deprecated, use robobk verify-model", file=sys.stderr)
    args.printed = None  # the old spelling has no --printed
    return verify_model(args)


def _fail(msg) -> int:
    print(f"robobk verify: error: {msg}", file=sys.stderr)
    return 2


def run(args) -> int:
    if args.net == "model" and not Path("model").exists():
        return _model(args)
    from petri.compose import product, with_initial
    from petri.errors import StateSpaceLimit
    from petri.io import load_net
    from verification.netcheck import verify_net
    from verification.properties import load_properties
    from verification.report import write_report

    if args.max_states is not None and args.max_states < 1:
        return _fail(f"--max-states expects a positive integer, found {args.max_states}")
    if args.portions is not None and args.portions < 0:
        return _fail(f"--portions expects a non-negative integer, found {args.portions}")
    changes = {}
    for item in args.initial:
        name, sep, val = item.partition("=")
        try:
            k = L.parse_int(val, None, None, "K", 0, L.MAX_TOKENS) if sep else None
        except NetFileError:
            k = None
        if k is None:
            return _fail(f"--initial expects PLACE=K with K an integer within 0..{L.MAX_TOKENS}, "
                         f"found {L.excerpt(item)}")
        changes[name.strip()] = k
    if args.portions is not None:
        changes["bowl"] = args.portions
    path = Path(args.net)
    net = load_net(path)
    if args.compose:
        parts = [net] + [load_net(p) for p in args.compose]
        net = _bound(parts, args.config) or product(*parts)
    if changes:
        net = with_initial(net, changes)
    prop_path = Path(args.properties) if args.properties else _default_properties(path)
    props = load_properties(prop_path, net) if prop_path else None
    try:
        rep = verify_net(net, props, max_states=args.max_states, source=str(path),
                         progress=True if args.progress else None, timing_config=args.config,
                         engine=args.engine)
    except StateSpaceLimit as exc:
        print(f"robobk verify: {args.net}: {exc}", file=sys.stderr)
        return EXIT_LIMIT
    if args.compose:
        rep["composed_with"] = list(args.compose)
    if changes:
        rep["initial_overrides"] = changes
    agree = True
    if args.cross_check == "spin" and rep["bounded"]:
        from verification.spin import cross_check

        cc = cross_check(net, rep["states"], rep["behaviour"]["deadlocks"] > 0,
                         bounds=list(rep["behaviour"]["place_bounds"].values()))
        rep["cross_check"] = cc
        agree = cc["agree"]
        if not agree:
            print(f"robobk verify: CROSS-CHECK MISMATCH with SPIN: states {cc['their_states']} "
                  f"(ours {cc['our_states']}), deadlock {cc['their_deadlock']} "
                  f"(ours {cc['our_deadlock']})", file=sys.stderr)
    out = write_report(rep, net, args.out)
    if args.json:
        print(json.dumps(rep, indent=2, default=str))
    else:
        _print_text(rep, out)
    return 0 if rep["all_hold"] and agree else 1


def _print_timed(t):
    if t["holds"]:
        print(f"       worst case {t['worst_case']} s (bound {t['bound_s']:g} s)"
              + ("" if t["triggered"] else "; the premise never holds without the response"))
        return
    steps = " ".join(f"{s['transition']}@{s['time']}" for s in t["trace"]) or "(the initial marking)"
    wait = "for ever" if t["forever"] else f"until {t['end_s']:g} s"
    print(f"       timed counterexample: {steps}; waits from {t['wait_from_s']:g} s {wait} "
          f"(bound {t['bound_s']:g} s)")


def _print_text(rep, out):
    w = print
    if rep["bounded"]:
        w(f"net {rep['net']!r}: {rep['states']:,} reachable markings, {rep['edges']:,} edges")
    else:
        w(f"net {rep['net']!r}: UNBOUNDED ({', '.join(rep['unbounded_places'])})")
    for r in rep["properties"]:
        mark = "holds" if r["holds"] else "FAILS"
        w(f"  {r['id']:<4} {mark:<6} {r['text'][:90]}")
        if r.get("timed"):
            _print_timed(r["timed"])
        elif not r["holds"] and r.get("trace") is not None:
            loop = f" (loops back to step {r['loop_start']})" if r.get("loop_start") is not None else ""
            w(f"       counterexample: {' '.join(r['trace']) or '(the initial marking)'}{loop}")
    if rep.get("cross_check"):
        cc = rep["cross_check"]
        w(f"  SPIN: {cc['their_states']:,} states, deadlock {cc['their_deadlock']}: "
          f"{'agrees' if cc['agree'] else 'MISMATCH'}")
    w(f"report: {out / 'report.html'}")
