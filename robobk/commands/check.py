"""``robobk check NET``: load, validate and explore a net; report deadlocks and bounds.

The analyses come out of the one exploration (:mod:`petri.summary`): the
search stores each state once, in breadth-first order, records the deadlock
states and which transitions fired; place bounds and the largest marking are
one compiled pass over the stored states, and a shortest trace to each
deadlock is found by walking the levels back.  No edges or parent pointers
are kept.  With
``--por`` the search runs over stubborn sets (:mod:`petri.por`): every
deadlock is still found, with a shortest trace in the reduced graph, and the
reduction is reported; place bounds and dead transitions are not preserved
by the reduction and are left out.

Exit status: 0 no deadlock, 1 a deadlock (or an unbounded net), 2 bad input,
3 the state limit was reached before the answer was known.
"""

from __future__ import annotations

import sys

from petri.errors import StateSpaceLimit, Unbounded
from petri.quick import PLAIN_MAX_STATES, summarise as summarise_net

from ..argtypes import integer

EXIT_LIMIT = 3


def register(sub):
    p = sub.add_parser("check", help="load a net (YAML or PNML), explore it, report deadlocks and bounds",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("net", help="net file: .yaml (robobk-net/1) or .pnml")
    p.add_argument("--max-states", type=integer(1), default=5_000_000, metavar="N",
                   help="stop after N reachable markings (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--por", action="store_true",
                   help="partial-order reduction (stubborn sets): deadlocks only, fewer states")
    p.add_argument("--engine", choices=("auto", "plain", "compiled"), default="auto",
                   help="search engine: plain Python, compiled (numba), or auto: plain up to "
                        "%d states, then compiled (default: %%(default)s)" % PLAIN_MAX_STATES)
    p.set_defaults(func=run)


def summarise(net, max_states, por=False, engine="auto"):
    """The ``check`` summary as a dict (the ``--json`` object)."""
    out = {
        "net": net.name,
        "places": len(net.places),
        "transitions": len(net.transitions),
    }
    if por:
        return _summarise_reduced(net, max_states, out)
    try:
        s = summarise_net(net, max_states=max_states, engine=engine)
    except Unbounded as exc:
        out.update(states=None, edges=None, deadlocks=None, bounded=False, safe=False,
                   dead_transitions=None, unbounded_places=exc.places, unbounded_trace=exc.trace)
        return out, None
    bounds = dict(zip(net.place_names, s.place_bounds))
    out.update(
        states=s.states,
        edges=s.edges,
        deadlocks=[{"marking": net.marking_dict(m), "trace": trace} for m, trace in s.deadlocks],
        bounded=True,
        safe=all(k <= 1 for k in bounds.values()),
        bound=max(bounds.values()) if bounds else 0,
        place_bounds=bounds,
        max_tokens_per_marking=s.max_tokens,
        dead_transitions=s.dead_transitions(),
    )
    return out, s


def _summarise_reduced(net, max_states, out):
    from petri.por import reduced_graph
    from petri.structural import structural_bounds

    g = reduced_graph(net, max_states=max_states)
    out.update(
        states=g.num_states,
        edges=g.num_edges,
        deadlocks=[{"marking": net.marking_dict(g.marking(d)), "trace": g.trace_to(d)}
                   for d in g.deadlocks()],
        bounded=True if all(b is not None for b in structural_bounds(net)) else None,
        safe=None, bound=None, place_bounds=None, max_tokens_per_marking=None,
        dead_transitions=None, reduction=g.reduction,
    )
    return out, g


def run(args) -> int:
    if args.max_states is not None and args.max_states < 1:
        print(f"robobk check: error: --max-states expects a positive integer, found {args.max_states}",
              file=sys.stderr)
        return 2
    from petri.io import load_net

    net = load_net(args.net)
    try:
        out, _ = summarise(net, args.max_states, por=args.por, engine=args.engine)
    except StateSpaceLimit as exc:
        print(f"robobk check: {args.net}: {exc}", file=sys.stderr)
        return EXIT_LIMIT
    if args.json:
        import json

        print(json.dumps(out, indent=2))
    else:
        _print_text(net, args.net, out)
    if out["bounded"] is False:
        return 1
    return 1 if out["deadlocks"] else 0


def _print_text(net, path, out):
    w = print
    w(f"net {net.name!r} ({path})")
    names = " ".join(net.place_names)
    w(f"  places:             {out['places']}" + (f"  ({names})" if len(names) < 90 else ""))
    labels = net.labels
    w(f"  transitions:        {out['transitions']}"
      + (f"  ({len(labels)} signals: {' '.join(labels)})" if labels and len(labels) < 20 else ""))
    if not out["bounded"]:
        w(f"  bounded:            NO: {', '.join(out['unbounded_places'])} can grow without limit")
        w(f"    pumping sequence: {' '.join(out['unbounded_trace'])}")
        return
    red = out.get("reduction")
    w(f"  reachable markings: {out['states']}"
      + (f"  (stubborn-set reduced; {red['fully_expanded']} fully expanded)" if red else ""))
    w(f"  edges:              {out['edges']}")
    if out["deadlocks"]:
        w(f"  deadlocks:          {len(out['deadlocks'])}")
        for d in out["deadlocks"][:10]:
            m = " + ".join(k if v == 1 else f"{v}·{k}" for k, v in d["marking"].items()) or "∅"
            w(f"    - {m}")
            w(f"      reached by: {' '.join(d['trace']) or '(the initial marking)'}")
        if len(out["deadlocks"]) > 10:
            w(f"    … {len(out['deadlocks']) - 10} more (use --json for all)")
    else:
        w("  deadlocks:          none")
    if red:
        w("  bounds, dead transitions: not computed (the reduction does not preserve them)")
        return
    safe = "safe (at most 1 token per place)" if out["safe"] else f"{out['bound']}-bounded, not safe"
    w(f"  bounded:            yes, {safe}")
    dead = out["dead_transitions"]
    w(f"  dead transitions:   {'none' if not dead else ', '.join(dead)}")
