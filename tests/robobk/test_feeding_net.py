"""The feeding net as data: the reconstruction of docs/feeding-net.md, and its PNML twin."""

from pathlib import Path

from petri import enabled, fire
from petri.io import dumps_pnml, load_net
from petri.statespace import explore

ROOT = Path(__file__).resolve().parents[2]
YAML = ROOT / "models" / "feeding.net.yaml"
PNML = ROOT / "models" / "feeding.pnml"
PLACES = [f"X{i}" for i in range(11)]
PAUSED = [f"X{i}" for i in range(1, 7)]           # the places a pause (u10) may interrupt
MEMORIES = [f"from_{p}" for p in PAUSED] + ["from_X8"]
SIGNALS = {f"u{i}" for i in range(1, 12)} | {"food_located", "move_away"}

# The spec's transition table, as (from, to, signal) triples over the state places X0-X10,
# plus the resume (u1 X9 -> the paused place), the end of the meal while paused (u10 X9 -> X0)
# and the move away from the mouth (X5, X6 -> X7 retract).
TABLE = (
    {("X0", "X1", "u1"), ("X1", "X2", "food_located"), ("X2", "X3", "u2"), ("X3", "X4", "u3"),
     ("X4", "X5", "u4"), ("X5", "X6", "u5"), ("X6", "X7", "u6"), ("X7", "X1", "u7"),
     ("X7", "X0", "u10"), ("X1", "X10", "u11"), ("X4", "X10", "u11"), ("X10", "X1", "u7"),
     ("X10", "X0", "u10"), ("X8", "X9", "u9"), ("X9", "X0", "u1"), ("X9", "X0", "u10"),
     ("X5", "X7", "move_away"), ("X6", "X7", "move_away")}
    | {(p, "X9", "u10") for p in PAUSED}
    | {("X9", p, "u1") for p in PAUSED}
    | {(p, "X8", "u8") for p in PLACES if p != "X8"}
)


def arcs(net):
    out = set()
    for t in net.transitions:
        (src,) = [p for p, _ in t.inputs if p in PLACES]
        (dst,) = [p for p, _ in t.outputs if p in PLACES]
        out.add((src, dst, t.label))
    return out


def state(net, m):
    return {p: k for p, k in net.marking_dict(m).items() if k and p in PLACES}


def test_places_and_actions():
    net = load_net(YAML)
    assert list(net.place_names) == PLACES + MEMORIES
    assert net.initial_marking == (1,) + (0,) * (len(PLACES) + len(MEMORIES) - 1)
    for p in net.places:
        assert p.description, f"{p.name} needs a description"
        assert (p.action is None) == (p.name in MEMORIES), f"{p.name}: an action iff a state"
    assert len({p.action for p in net.places if p.action}) == 11


def test_transitions_are_the_spec_table():
    net = load_net(YAML)
    assert arcs(net) == TABLE
    assert set(net.labels) == SIGNALS


def test_one_state_at_a_time_and_x9_always_remembers_one_place():
    ss = explore(load_net(YAML))
    net = load_net(YAML)
    mem = [net.place_index[p] for p in MEMORIES]
    x8, x9 = net.place_index["X8"], net.place_index["X9"]
    # 11 states; X9 and X8 with each of their memories: a pause from X1-X6 (X9 and, after a
    # stop pressed while paused, X8) or the stop (from_X8)
    assert ss.num_states == 11 + 2 * len(PAUSED)
    for m in ss.markings:
        assert sum(m[:len(PLACES)]) == 1
        assert sum(m[i] for i in mem) == m[x8] + m[x9]      # a memory exactly in X8 and X9
    assert ss.deadlocks() == []


def test_resume_returns_to_the_paused_place_and_the_stop_only_goes_home():
    net = load_net(YAML)
    for p in PAUSED:
        m = fire(net, net.marking({p: 1}), f"u10_{p}_X9")
        u1 = [t for t in enabled(net, m) if net.transition(t).label == "u1"]
        assert len(u1) == 1 and state(net, fire(net, m, u1[0])) == {p: 1}
        assert fire(net, m, u1[0]) == net.marking({p: 1})   # the memory is spent
        # a stop while paused forgets the pause: release, then the confirmation goes home
        m = fire(net, m, "u8_X9_X8")
        (u9,) = [t for t in enabled(net, m) if net.transition(t).label == "u9"]
        m = fire(net, m, u9)
        (u1,) = [t for t in enabled(net, m) if net.transition(t).label == "u1"]
        assert fire(net, m, u1) == net.marking({"X0": 1})


def test_estop_from_everywhere_but_x8():
    net = load_net(YAML)
    for p in PLACES:
        m = net.marking({p: 1, "from_X5": 1} if p == "X9" else {p: 1})
        u8 = [t for t in enabled(net, m) if net.transition(t).label == "u8"]
        if p == "X8":
            assert u8 == []
        else:
            assert len(u8) == 1 and state(net, fire(net, m, u8[0])) == {"X8": 1}


def test_pnml_twin_has_not_drifted():
    yaml_net = load_net(YAML)
    assert load_net(PNML) == yaml_net
    assert PNML.read_text(encoding="utf-8") == dumps_pnml(yaml_net), (
        "models/feeding.pnml is stale: run robobk export models/feeding.net.yaml models/feeding.pnml"
    )
