"""The feeding net as data: the reconstruction of docs/feeding-net.md, and its PNML twin."""

from pathlib import Path

from petri import enabled, fire
from petri.io import dumps_pnml, load_net
from petri.statespace import explore

ROOT = Path(__file__).resolve().parents[2]
YAML = ROOT / "models" / "feeding.net.yaml"
PNML = ROOT / "models" / "feeding.pnml"
PLACES = [f"X{i}" for i in range(11)]
SIGNALS = {f"u{i}" for i in range(1, 12)} | {"food_located"}

# The spec's transition table, as (from, to, signal) triples.
TABLE = (
    {("X0", "X1", "u1"), ("X1", "X2", "food_located"), ("X2", "X3", "u2"), ("X3", "X4", "u3"),
     ("X4", "X5", "u4"), ("X5", "X6", "u5"), ("X6", "X7", "u6"), ("X7", "X1", "u7"),
     ("X7", "X0", "u10"), ("X1", "X10", "u11"), ("X4", "X10", "u11"), ("X10", "X1", "u7"),
     ("X10", "X0", "u10"), ("X8", "X9", "u9"), ("X9", "X0", "u1")}
    | {(f"X{i}", "X9", "u10") for i in range(1, 7)}
    | {(p, "X8", "u8") for p in PLACES if p != "X8"}
)


def arcs(net):
    out = set()
    for t in net.transitions:
        (src,) = [p for p, _ in t.inputs]
        (dst,) = [p for p, _ in t.outputs]
        out.add((src, dst, t.label))
    return out


def test_places_and_actions():
    net = load_net(YAML)
    assert list(net.place_names) == PLACES
    assert net.initial_marking == (1,) + (0,) * 10
    for p in net.places:
        assert p.description and p.action, f"{p.name} needs a description and an action"
    assert len({p.action for p in net.places}) == 11


def test_transitions_are_the_spec_table():
    net = load_net(YAML)
    assert len(net.transitions) == len(TABLE) == 31
    assert arcs(net) == TABLE
    assert set(net.labels) == SIGNALS


def test_eleven_states_one_token_each():
    ss = explore(load_net(YAML))
    assert ss.num_states == 11
    assert all(sum(m) == 1 for m in ss.markings)
    assert ss.deadlocks() == []


def test_estop_from_everywhere_but_x8():
    net = load_net(YAML)
    for p in PLACES:
        m = net.marking({p: 1})
        u8 = [t for t in enabled(net, m) if net.transition(t).label == "u8"]
        if p == "X8":
            assert u8 == []
        else:
            assert len(u8) == 1 and fire(net, m, u8[0]) == net.marking({"X8": 1})


def test_pnml_twin_has_not_drifted():
    yaml_net = load_net(YAML)
    assert load_net(PNML) == yaml_net
    assert PNML.read_text(encoding="utf-8") == dumps_pnml(yaml_net), (
        "models/feeding.pnml is stale: run robobk export models/feeding.net.yaml models/feeding.pnml"
    )
