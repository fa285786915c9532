"""Verify a net against its property file: everything ``robobk verify`` reports.

:func:`verify_net` explores the net, reads off its behavioural properties,
runs the structural analyses, checks each CTL property with a counterexample
or a witness, and returns one JSON-ready dict (the ``report.json`` of
``docs/verification.md``).
"""

from __future__ import annotations

import time

from petri import structural as S
from petri.ctl import check, to_text
from petri.errors import Unbounded

__all__ = ["verify_net", "structural_summary", "trace_markings", "explore", "REPORT_VERSION"]

REPORT_VERSION = 1


def trace_markings(net, g, states):
    """The marking (as ``{place: tokens}``) of each state along a path."""
    return [net.marking_dict(g.marking(s)) for s in states]


def structural_summary(net, limit: int = 2000) -> dict:
    """P- and T-invariants, minimal siphons and traps, net class and Commoner's condition.

    Each enumeration that grows beyond ``limit`` is reported as
    ``"skipped: …"`` instead of a list.
    """
    out = {}
    for key, fn in (("p_invariants", S.p_invariants), ("t_invariants", S.t_invariants)):
        try:
            out[key] = fn(net, limit)
        except S.StructuralLimit as exc:
            out[key] = f"skipped: {exc}"
    try:
        out["siphons"] = S.minimal_siphons(net, limit)
        out["traps"] = S.minimal_traps(net, limit)
        out["commoner"] = S.commoner(net, limit)
    except S.StructuralLimit as exc:
        out["siphons"] = out["traps"] = f"skipped: {exc}"
        out["commoner"] = None
    out["free_choice"] = S.is_free_choice(net)
    out["state_machine"] = S.is_state_machine(net)
    out["marked_graph"] = S.is_marked_graph(net)
    out["ordinary"] = net.is_ordinary
    covered = S.structural_bounds(net, limit)
    out["structurally_bounded"] = all(b is not None for b in covered)
    return out


def _is_invariant(net, places) -> bool:
    """Whether the token sum over ``places`` is a P-invariant (every transition adds to
    them as many tokens as it takes)."""
    inside = {net.place_index[p] for p in places}
    for t in net.transitions:
        arcs = [(p, w) for p, w in t.outputs] + [(p, -w) for p, w in t.inputs]
        if sum(w for p, w in arcs if net.place_index[p] in inside):
            return False
    return True


def explore(net, max_states=None, progress=None, engine: str = "auto"):
    """The reachability graph the checks run on: for ``engine="auto"`` the plain one of
    :mod:`petri.plaingraph` (no numpy, numba or scipy to load) up to its
    :data:`~petri.plaingraph.PLAIN_MAX_STATES` states, else the compiled one of
    :mod:`petri.fast`; ``"plain"`` or ``"compiled"`` forces one (``robobk verify --engine``)."""
    if engine not in ("auto", "plain", "compiled"):
        raise ValueError(f"engine must be 'auto', 'plain' or 'compiled', not {engine!r}")
    if engine != "compiled":
        from petri.plaingraph import PLAIN_MAX_STATES, plain_graph

        give_up = PLAIN_MAX_STATES if engine == "auto" else None
        if max_states is not None:
            give_up = max_states if give_up is None else min(give_up, max_states)
        g = plain_graph(net, give_up)
        if g is not None:
            return g
    from petri.fast import reachability_graph

    return reachability_graph(net, max_states, progress=progress)


def behaviour(g) -> dict:
    """The behavioural summary of ``g`` (:func:`petri.behaviour.behaviour`), computed by the
    engine that explored it."""
    if getattr(g, "engine", None) == "plain":
        from petri.plaingraph import behaviour as plain

        return plain(g)
    from petri.behaviour import behaviour as compiled

    return compiled(g)


def verify_net(net, props=None, *, max_states: int | None = 5_000_000, source=None,
               progress=None, timing_config=None, engine: str = "auto") -> dict:
    """Check ``net`` and its properties.

    Parameters
    ----------
    net : Net
    props : PropertySet or None
    max_states : int or None
    source : str, optional
        The net file, for the report.
    engine : str
        The reachability graph's engine (:func:`explore`); every engine gives the same report
        but for ``timings`` and ``engine``.
    timing_config : path, optional
        The supervisor configuration timing the timed properties (default: the property
        file's ``timing.config``; ``verification.timing``).

    Returns
    -------
    dict
        The report (keys in ``docs/verification.md``).  ``bounded`` is false
        and ``unbounded_places`` set when the net is unbounded, in which case
        no property can be checked and each is reported as failing.

    Raises
    ------
    StateSpaceLimit
        When the state space exceeds ``max_states``.
    """
    t0 = time.perf_counter()
    rep = {
        "version": REPORT_VERSION,
        "net": net.name,
        "file": source,
        "properties_file": getattr(props, "file", None),
        "places": len(net.places),
        "transitions": len(net.transitions),
        "place_names": list(net.place_names),
        "timings": {},
    }
    try:
        g = explore(net, max_states, progress, engine)
    except Unbounded as exc:
        from petri.coverability import coverability
        from petri.errors import PetriError

        try:
            cov = coverability(net)
        except PetriError:
            cov = {"unbounded": exc.places, "nodes": None}
        rep.update(bounded=False, states=None, edges=None, unbounded_places=cov["unbounded"],
                   unbounded_trace=exc.trace, coverability_nodes=cov["nodes"])
        rep["properties"] = [
            {"id": p.id, "text": p.text, "formula": p.formula, "holds": False, "trace": exc.trace,
             "loop_start": None, "kind": "unbounded", "markings": []}
            for p in (props.properties if props else ())
        ]
        rep["all_hold"] = False
        rep["timings"]["total"] = time.perf_counter() - t0
        return rep
    rep["timings"]["explore"] = g.seconds
    rep.update(bounded=True, states=g.num_states, edges=g.num_edges,
               engine=getattr(g, "engine", "compiled"))
    t = time.perf_counter()
    rep["behaviour"] = behaviour(g)
    rep["timings"]["behaviour"] = time.perf_counter() - t
    t = time.perf_counter()
    rep["structural"] = structural_summary(net)
    rep["timings"]["structural"] = time.perf_counter() - t
    t = time.perf_counter()
    rows = []
    from verification.timing import check_timed, timing_source

    timed_rows, timed = check_timed(net, props, timing_source(props, timing_config),
                                    max_classes=max_states or 5_000_000)
    timed_rows = {r["id"]: r for r in timed_rows}
    for p in (props.properties if props else ()):
        if p.id in timed_rows:
            rows.append(timed_rows[p.id])
            continue
        t1 = time.perf_counter()
        r = check(g, p.tree)
        row = {
            "id": p.id, "text": p.text, "formula": to_text(p.tree), "holds": r.holds,
            "trace": r.trace if (not r.holds or r.kind == "witness") else [],
            "loop_start": r.loop_start, "kind": r.kind,
            "markings": trace_markings(net, g, r.states),
        }
        if not r.holds:
            row["trace"] = r.trace
        if p.invariant:
            inv = _is_invariant(net, p.invariant)
            row["structural_invariant"] = inv
            if not inv:
                row["holds"] = False
                row["kind"] = row["kind"] or "structural"
        row["seconds"] = time.perf_counter() - t1
        if row["holds"] and row["kind"] != "witness":
            row["trace"], row["markings"], row["loop_start"], row["kind"] = [], [], None, None
        rows.append(row)
    rep["properties"] = rows
    if timed:
        rep["timed"] = timed
    rep["timings"]["properties"] = time.perf_counter() - t
    rep["all_hold"] = all(r["holds"] for r in rows)
    rep["timings"]["total"] = time.perf_counter() - t0
    return rep
