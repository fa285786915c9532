"""Structural analysis: invariants checked against their definition and the state space."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from petri import Net, Place, Transition
from petri.behaviour import behaviour, home_states, is_live
from petri.coverability import coverability
from petri.examples import counter_net, mutex_net, philosophers, producer_consumer
from petri.fast import reachability_graph
from petri.io import load_net
from petri.structural import (StructuralLimit, commoner, is_free_choice, is_state_machine,
                              max_trap_in, minimal_siphons, minimal_traps, p_invariants,
                              semiflows, structural_bounds, t_invariants)

FEEDING = Path(__file__).resolve().parents[2] / "models" / "feeding.net.yaml"
MCC = Path(__file__).resolve().parents[1] / "data" / "mcc"


def _vec(net, d, names):
    v = np.zeros(len(names), dtype=np.int64)
    for k, w in d.items():
        v[names.index(k)] = w
    return v


@pytest.mark.parametrize("net", [mutex_net(), philosophers(4), load_net(FEEDING),
                                 load_net(MCC / "SharedMemory-PT-000005" / "model.pnml")],
                         ids=lambda n: n.name)
def test_p_invariants_are_invariant_and_minimal(net):
    invs = p_invariants(net)
    assert invs
    names = list(net.place_names)
    g = reachability_graph(net)
    ma = g.marking_array()
    sups = []
    for inv in invs:
        y = _vec(net, inv, names)
        assert (y >= 0).all() and (y @ net.incidence == 0).all()
        assert len(set(ma @ y)) == 1            # constant over every reachable marking
        sups.append(frozenset(inv))
    for a, b in [(a, b) for a in sups for b in sups if a != b]:
        assert not a < b                           # minimal supports


STATES = [f"X{i}" for i in range(11)]


def feeding_states():
    """The feeding net on its states X0-X10 alone (the from_X* memories dropped): the
    reconstruction's state machine."""
    net = load_net(FEEDING)
    keep = lambda arcs: {p: w for p, w in arcs if p in STATES}   # noqa: E731
    return Net("feeding-states", [p for p in net.places if p.name in STATES],
               [Transition(t.name, label=t.label, inputs=keep(t.inputs), outputs=keep(t.outputs))
                for t in net.transitions], initial={"X0": 1})


def test_feeding_one_token_invariant_holds_structurally():
    net = load_net(FEEDING)
    invs = p_invariants(net)
    assert {p: 1 for p in STATES} in invs
    # and a second semiflow: every place but X8 and X9, with the memory X8 or X9 carries
    assert {**{p: 1 for p in STATES if p not in ("X8", "X9")},
            **{p: 1 for p in net.place_names if p.startswith("from_")}} in invs and len(invs) == 2
    assert structural_bounds(net) == [1] * len(net.places)


def test_t_invariants_reproduce_the_marking():
    net = mutex_net()
    invs = t_invariants(net)
    assert sorted(map(sorted, invs)) == [["enter1", "leave1"], ["enter2", "leave2"]]
    for inv in invs:
        x = _vec(net, inv, list(net.transition_names))
        assert (net.incidence @ x == 0).all()


def test_semiflow_limit():
    # n independent 2-place cycles joined by one place: many semiflows
    with pytest.raises(StructuralLimit):
        semiflows(np.vstack([np.eye(12, dtype=np.int64), -np.eye(12, dtype=np.int64)] * 3), limit=5)


def _is_siphon(net, s):
    pre, post = net.pre > 0, net.post > 0
    idx = [net.place_index[p] for p in s]
    into = post[idx].any(axis=0)
    out = pre[idx].any(axis=0)
    return bool((~into | out).all())


def _minimal_by_brute_force(net, prop):
    """Every minimal non-empty place set with ``prop``, by enumerating all subsets."""
    names = list(net.place_names)
    found = []
    for k in range(1, len(names) + 1):
        for combo in itertools.combinations(names, k):
            s = frozenset(combo)
            if not any(f <= s for f in found) and prop(net, combo):
                found.append(s)
    return sorted(map(sorted, found))


def _is_trap(net, s):
    pre, post = net.pre > 0, net.post > 0
    idx = [net.place_index[p] for p in s]
    return bool((~pre[idx].any(axis=0) | post[idx].any(axis=0)).all())


def test_siphons_and_traps():
    net = philosophers(3)
    sis, trs = minimal_siphons(net), minimal_traps(net)
    assert sis and trs
    # against the definition, over all 2^15 place sets: exactly the minimal ones, each once
    assert sorted(map(sorted, sis)) == _minimal_by_brute_force(net, _is_siphon)
    assert sorted(map(sorted, trs)) == _minimal_by_brute_force(net, _is_trap)
    rev = net.replace(transitions=[Transition(t.name, inputs=t.outputs, outputs=t.inputs)
                                   for t in net.transitions])
    assert sorted(map(sorted, minimal_siphons(rev))) == sorted(map(sorted, trs))
    assert max_trap_in(net, net.place_names) == list(net.place_names)


def test_commoner_on_free_choice_nets_matches_liveness():
    feed = feeding_states()
    assert is_free_choice(feed) and is_state_machine(feed)
    c = commoner(feed)
    g = reachability_graph(feed)
    assert c["free_choice"] and c["holds"] and c["live"] is True
    assert is_live(g)
    # a free-choice net that dies: the token leaves a cycle for a sink
    dying = Net("dying", [Place("a"), Place("b"), Place("sink")],
                [Transition("ab", inputs=["a"], outputs=["b"]),
                 Transition("ba", inputs=["b"], outputs=["a"]),
                 Transition("out", inputs=["b"], outputs=["sink"])], initial={"a": 1})
    c2 = commoner(dying)
    assert c2["free_choice"] and not c2["holds"] and c2["live"] is False
    assert not is_live(reachability_graph(dying))


def test_behaviour_summary():
    b = behaviour(reachability_graph(philosophers(3)))
    # everybody holds the left fork, or everybody the right one
    assert b["deadlocks"] == 2 and not b["live"] and not b["reversible"] and b["safe"]
    assert len(b["first_deadlock"]) == 3
    m = reachability_graph(mutex_net())
    assert list(home_states(m)) == [0, 1, 2]
    pc = behaviour(reachability_graph(producer_consumer(3)))
    assert pc["bound"] == 3 and not pc["safe"]


def test_karp_miller_reports_unbounded_places():
    cov = coverability(counter_net())
    assert cov["unbounded"] == ["count"] and cov["bounds"]["clock"] == 1
    assert coverability(mutex_net())["unbounded"] == []
    grow = Net("grow", [Place("a"), Place("b"), Place("c")],
               [Transition("t", inputs=["a"], outputs=["a", "b"]),
                Transition("u", inputs={"b": 2}, outputs=["c"])], initial={"a": 1})
    assert coverability(grow)["unbounded"] == ["b", "c"]


def _naive_split(zero, new):
    """The definition: sort by support size, keep a row unless its support repeats a kept one
    or a kept row's support (a new row's, for a ``zero`` row) lies inside it."""
    tagged = sorted([(r, False) for r in zero] + [(r, True) for r in new], key=lambda x: len(x[0][2]))
    kept, kinds = [], []
    for r, is_new in tagged:
        s = r[2]
        if any(k[2] == s for k in kept):
            continue
        if any(k[2] <= s for k, kn in zip(kept, kinds) if is_new or kn):
            continue
        kept.append(r)
        kinds.append(is_new)
    return kept


@settings(max_examples=300)
@given(st.lists(st.frozensets(st.integers(0, 11), min_size=1, max_size=6), max_size=25),
       st.lists(st.frozensets(st.integers(0, 11), min_size=1, max_size=6), min_size=1, max_size=25))
def test_the_indexed_minimal_support_split_is_the_definitions(zero_sups, new_sups):
    """The split indexes kept supports by their rarest element; it keeps exactly the rows the
    quadratic definition keeps, in the same order."""
    from petri.structural import _minimal_support_split

    # ``zero`` rows are minimal among themselves (as the Farkas step hands them over)
    zero = [({}, {}, s) for s in zero_sups if not any(o < s for o in zero_sups)]
    zero = [r for i, r in enumerate(zero) if r[2] not in [q[2] for q in zero[:i]]]
    new = [({}, {}, s) for s in new_sups]
    assert [r[2] for r in _minimal_support_split(zero, new)] == [r[2] for r in _naive_split(zero, new)]
