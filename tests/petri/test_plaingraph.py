"""``petri.plaingraph`` and the plain CTL evaluator give the compiled engine's answers.

``robobk verify`` and the bundle check run small nets on the plain graph (no numpy, numba or
scipy); these compare every figure they report with the compiled graph of :mod:`petri.fast`
and the array evaluator: the graph's numbering, the behaviour, and each property's verdict,
trace, states and loop, on the shipped nets, the MCC nets and random small nets.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from petri import behaviour as compiled_behaviour
from petri import plaingraph
from petri.ctl import check, parse
from petri.fast import reachability_graph
from petri.io import load_net
from petri.plaingraph import plain_graph
from verification.netcheck import verify_net
from verification.properties import load_properties

from . import test_statespace_fast as base

ROOT = Path(__file__).resolve().parents[2]
MCC = ROOT / "tests" / "data" / "mcc"
SMALL_MCC = [p for p in sorted(MCC.glob("*/model.pnml"))
             if p.parent.name not in ("Philosophers-PT-000010", "Peterson-PT-2")]


def formulas(net):
    """CTL formulas over ``net``'s first places and transitions: every operator, and both
    verdicts on most nets (so that counterexamples and witnesses are compared)."""
    p, q = net.place_names[0], net.place_names[-1]
    out = ["AG !deadlock", "EF deadlock", f"AG EF {p}", f"EF ({p} & {q})", f"AG ({p} -> AF !{p})",
           f"EG {p}", f"E[!{q} U {p}]", f"A[true U {q}]", f"AG ({p} + 2 * {q} <= 3)",
           f"EF (EG !{p})", f"!EF {p} | AG {q}", "AG EG true"]
    # a transition whose name the parser reads (a product's are "a|b")
    t = next((n for n in net.transition_names if re.fullmatch(r"[A-Za-z_]\w*", n)), None)
    if t is not None:
        out += [f"AG ({p} -> EX[{t}] true)", f"AX[!{t}] {p}", f"enabled({t}) | AX {q}",
                f"E[true U[!{t}] {q}]"]
    return out


def result(r):
    return (r.holds, r.trace, [int(s) for s in r.states], r.loop_start, r.kind)


def assert_same_graph(net, pg, g):
    assert pg.engine == "plain"
    assert (pg.num_states, pg.num_edges) == (g.num_states, g.num_edges)
    assert pg.markings == g.markings
    assert list(pg.offsets) == g.offsets.tolist() and list(pg.dst) == g.dst.tolist()
    assert list(pg.trans) == g.trans.tolist()
    assert list(pg.pred) == g.pred.tolist() and list(pg.pred_t) == g.pred_t.tolist()
    assert pg.deadlocks() == g.deadlocks() and pg.dead_transitions() == g.dead_transitions()
    assert pg.place_bounds() == g.place_bounds()
    assert pg.max_tokens_per_marking() == g.max_tokens_per_marking()
    assert plaingraph.behaviour(pg) == compiled_behaviour.behaviour(g)
    for text in formulas(net):
        f = parse(text, net)
        assert result(check(pg, f)) == result(check(g, f)), text


SHIPPED = [ROOT / "models" / f"{n}.net.yaml" for n in ("feeding", "plant", "faults")]


@pytest.mark.parametrize("path", SHIPPED + SMALL_MCC,
                         ids=lambda p: p.parent.name if p.name == "model.pnml" else p.name)
def test_plain_graph_equals_the_compiled_one(path):
    net = load_net(path)
    assert_same_graph(net, plain_graph(net), reachability_graph(net))


def comparable(rep):
    """The report without its timings (and the engine's name)."""
    rep = dict(rep, timings=None, engine=None)
    rep["properties"] = [dict(r, seconds=None) for r in rep["properties"]]
    return rep


def test_verify_reports_are_the_same_on_both_engines():
    net = load_net(ROOT / "models" / "feeding.net.yaml")
    props = load_properties(ROOT / "models" / "feeding.properties.yaml", net)
    plain = verify_net(net, props, engine="plain")
    compiled = verify_net(net, props, engine="compiled")
    assert plain["engine"] == "plain" and compiled["engine"] == "compiled"
    assert comparable(plain) == comparable(compiled)
    assert plain["properties"] and plain["structural"]["p_invariants"]


def test_the_bundle_model_gives_the_same_verdicts():
    # the bound model robobk.config.bundle checks before motion, with its property file
    from robobk.config.bundle import bound_model
    from robobk.safety import SafetyLimits
    from robobk.supervisor import SupervisorConfig

    net, _ = bound_model(load_net(ROOT / "models" / "feeding.net.yaml"), SupervisorConfig(),
                         SafetyLimits())
    props = load_properties(ROOT / "models" / "composed.properties.yaml", net)
    pg, g = plain_graph(net), reachability_graph(net)
    assert_same_graph(net, pg, g)
    assert props.properties
    for p in props.properties:
        assert result(check(pg, p.tree)) == result(check(g, p.tree)), p.id


def test_auto_hands_over_above_the_threshold(monkeypatch):
    net = load_net(MCC / "SharedMemory-PT-000005" / "model.pnml")  # 1,863 states
    monkeypatch.setattr(plaingraph, "PLAIN_MAX_STATES", 1000)
    assert plain_graph(net, 1000) is None
    rep = verify_net(net, None, engine="auto")
    assert rep["engine"] == "compiled" and rep["states"] == 1863
    monkeypatch.setattr(plaingraph, "PLAIN_MAX_STATES", 2000)
    assert verify_net(net, None, engine="auto")["engine"] == "plain"


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base.small_nets())
def test_plain_graph_agrees_on_random_nets(net):
    # capacities, inhibitors, weights; nets beyond 300 states or unbounded are the compiled
    # engine's (plain_graph gives up on them)
    pg = plain_graph(net, 300)
    outcome = base.outcome(lambda n: reachability_graph(n, max_states=300), net)
    if pg is None:
        assert outcome[0] != "ok" or outcome[1].num_states >= 300
        return
    assert outcome[0] == "ok"
    assert_same_graph(net, pg, outcome[1])
