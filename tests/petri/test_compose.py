"""Synchronous product: semantics on small nets, and the composed feeding model for k portions."""

from __future__ import annotations

from pathlib import Path

import pytest

from petri import Net, Place, Transition
from petri.compose import product, with_initial
from petri.ctl import check
from petri.errors import NetValidationError
from petri.fast import reachability_graph
from petri.io import load_net
from verification.properties import load_properties

MODELS = Path(__file__).resolve().parents[2] / "models"


def test_shared_labels_synchronise_local_ones_interleave():
    a = Net("a", [Place("a0"), Place("a1")],
            [Transition("go", label="s", inputs=["a0"], outputs=["a1"]),
             Transition("back", label="r", inputs=["a1"], outputs=["a0"])], initial={"a0": 1})
    b = Net("b", [Place("b0"), Place("b1")],
            [Transition("s1", label="s", inputs=["b0"], outputs=["b1"]),
             Transition("s2", label="s", inputs=["b1"], outputs=["b0"])], initial={"b0": 1})
    p = product(a, b)
    assert sorted(p.transition_names) == ["back", "go|s1", "go|s2"]
    g = reachability_graph(p)
    # go needs a partner: b alternates with each synchronised step; back is local to a
    assert g.num_states == 4
    assert check(g, "AG (a1 -> EX[r] a0)").holds


def test_place_clash_is_an_error():
    a = Net("a", [Place("x")], [], initial={"x": 1})
    with pytest.raises(NetValidationError, match="distinct across the composed nets"):
        product(a, Net("b", [Place("x")], []))
    with pytest.raises(NetValidationError, match="unknown place 'nope'"):
        with_initial(a, {"nope": 2})


def composed(k):
    nets = [load_net(MODELS / n) for n in ("feeding.net.yaml", "plant.net.yaml", "faults.net.yaml")]
    return with_initial(product(*nets), {"bowl": k})


@pytest.mark.parametrize("k", [1, 10, 100, 1000])
def test_composed_model_p1_p9_hold_and_stay_finite(k):
    net = composed(k)
    g = reachability_graph(net)
    props = load_properties(MODELS / "composed.properties.yaml", net)
    failing = [p.id for p in props.properties if not check(g, p.tree).holds]
    assert failing == []
    assert g.place_bounds()["bowl"] == k
    assert 0 < g.num_states < 200 * (k + 1)          # linear in the portions (144·k + 3)


def test_composed_model_with_an_empty_bowl_cannot_feed():
    net = composed(0)
    g = reachability_graph(net)
    props = {p.id: p for p in load_properties(MODELS / "composed.properties.yaml", net).properties}
    assert not check(g, props["P6"].tree).holds
    assert check(g, props["P9"].tree).holds


def test_a_fault_without_reaction_breaks_p9():
    nets = [load_net(MODELS / n) for n in ("feeding.net.yaml", "plant.net.yaml", "faults.net.yaml")]
    faults = nets[2]
    # the camera fault no longer blocks the food search: the supervisor may keep searching
    extra = [Transition(f"ignore_camera_{s}", label=s, inputs=["camera_lost"], outputs=["camera_lost"])
             for s in ("u11", "u7")]
    faults = faults.replace(transitions=list(faults.transitions) + extra)
    net = with_initial(product(nets[0], nets[1], faults), {"bowl": 2})
    g = reachability_graph(net)
    props = {p.id: p for p in load_properties(MODELS / "composed.properties.yaml", net).properties}
    r = check(g, props["P9"].tree)
    assert not r.holds and r.loop_start is not None   # a lasso: X1 -> X10 -> X1 … forever
