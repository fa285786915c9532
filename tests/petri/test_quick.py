"""``petri.quick``: the plain search of small nets gives the compiled engine's answers."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from petri import quick
from petri.errors import StateSpaceLimit, Unbounded
from petri.examples import counter_net, philosophers, producer_consumer, readers_writers
from petri.firing import fire_sequence
from petri.io import load_net
from petri.quick import plain_summary, summarise
from petri.statespace import explore

from . import test_statespace_fast as base

ROOT = Path(__file__).resolve().parents[2]
MCC = ROOT / "tests" / "data" / "mcc"
NETS = [ROOT / "models" / "feeding.net.yaml"] + sorted(MCC.glob("*/model.pnml"))


def figures(s):
    """Every figure ``robobk check`` prints."""
    return (s.states, s.edges, s.deadlocks, list(s.place_bounds), s.max_tokens,
            s.dead_transitions())


def assert_same(net, plain, compiled):
    assert plain.engine == "plain" and compiled.engine in ("set", "graph")
    assert figures(plain) == figures(compiled)
    for marking, trace in plain.deadlocks:  # each trace is a real run to its deadlock
        assert fire_sequence(net, trace)[-1] == marking


@pytest.mark.parametrize("path", NETS, ids=lambda p: p.parent.name if p.name == "model.pnml" else p.name)
def test_plain_search_equals_the_compiled_one(path):
    net = load_net(path)
    assert_same(net, summarise(net, engine="plain"), summarise(net, engine="compiled"))


def explicit_figures(net, ss):
    """The same figures from the explicit search with parent pointers (no numba: fast)."""
    pb = ss.place_bounds()
    return (ss.num_states, ss.num_edges, [(ss.markings[d], ss.trace_to(d)) for d in ss.deadlocks()],
            [pb[p] for p in net.place_names], ss.max_tokens_per_marking(), ss.dead_transitions())


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base.small_nets())
def test_plain_agrees_with_the_explicit_search(net):
    # the quick oracle (pure Python both): capacities, inhibitors, weights, pumping
    a = base.outcome(lambda n: summarise(n, max_states=300, engine="plain"), net)
    b = base.outcome(lambda n: explore(n, max_states=300), net)
    assert a[0] == b[0]
    if a[0] == "ok":
        assert figures(a[1]) == explicit_figures(net, b[1])
    elif a[0] == "unbounded":
        assert a[1] == b[1]


def test_feeding_net_agrees_with_the_explicit_search():
    net = load_net(ROOT / "models" / "feeding.net.yaml")
    assert figures(summarise(net)) == explicit_figures(net, explore(net))


@pytest.mark.parametrize("net", [producer_consumer(3), readers_writers(3)], ids=lambda n: n.name)
def test_counters_widen_their_fields(net):
    # counts above 1 overflow the first one-bit fields: the search restarts wider, same answers
    s = summarise(net, engine="plain")
    assert max(s.place_bounds) > 1
    assert_same(net, s, summarise(net, engine="compiled"))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base.small_nets())
def test_plain_agrees_with_compiled_on_random_nets(net):
    # capacities, inhibitors, weights, unbounded places: the same outcome, the same witness
    a = base.outcome(lambda n: summarise(n, max_states=300, engine="plain"), net)
    b = base.outcome(lambda n: summarise(n, max_states=300, engine="compiled"), net)
    assert a[0] == b[0]
    if a[0] == "ok":
        assert figures(a[1]) == figures(b[1])
    elif a[0] == "unbounded":
        assert a[1] == b[1]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base.small_nets())
def test_handing_over_agrees_with_compiled_on_random_nets(net):
    # the automatic engine with a low threshold: the plain search defers the pumping test
    # (a search that ends is bounded), hands over above 40 states, and still finds a pumping
    # sequence before reporting a state limit below the threshold
    def auto(n):
        saved = quick.PLAIN_MAX_STATES
        quick.PLAIN_MAX_STATES = 40
        try:
            return summarise(n, max_states=30)
        finally:
            quick.PLAIN_MAX_STATES = saved
    a = base.outcome(auto, net)
    b = base.outcome(lambda n: summarise(n, max_states=30, engine="compiled"), net)
    assert a[0] == b[0]
    if a[0] == "ok":
        assert figures(a[1]) == figures(b[1])
    elif a[0] == "unbounded":
        assert a[1] == b[1]


def test_unbounded_and_limit():
    with pytest.raises(Unbounded) as plain:
        summarise(counter_net(), engine="plain")
    with pytest.raises(Unbounded) as compiled:
        summarise(counter_net(), engine="compiled")
    assert (plain.value.places, plain.value.trace) == (compiled.value.places, compiled.value.trace)
    with pytest.raises(StateSpaceLimit):
        summarise(philosophers(5), max_states=100, engine="plain")


def test_large_nets_go_to_the_compiled_engine(monkeypatch):
    net = philosophers(6)  # 729 states
    assert plain_summary(net, give_up=700) is None
    monkeypatch.setattr(quick, "PLAIN_MAX_STATES", 700)
    s = summarise(net)
    assert s.engine == "set" and s.states == 729
    monkeypatch.setattr(quick, "PLAIN_MAX_STATES", 729)
    assert summarise(net).engine == "plain"
    with pytest.raises(StateSpaceLimit):  # the limit below the threshold is the plain search's
        summarise(net, max_states=500)


def test_bad_engine():
    with pytest.raises(ValueError, match="engine"):
        summarise(philosophers(2), engine="fast")
