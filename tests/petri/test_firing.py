"""The firing rule, and the reasons NotEnabled gives."""

import pytest
from hypothesis import given, settings

from petri import Net, NotEnabled, Place, Transition, enabled, fire, fire_sequence, is_enabled
from petri.examples import mutex_net, producer_consumer
from petri.testing import nets


def test_mutex_excludes():
    net = mutex_net()
    m = fire(net, net.initial_marking, "enter1")
    assert enabled(net, m) == ["leave1"]
    with pytest.raises(NotEnabled) as exc:
        fire(net, m, "enter2")
    assert "input place 'lock' holds 0 token(s), needs 1" in str(exc.value)
    assert exc.value.transition == "enter2"


def test_weights_and_capacity():
    net = producer_consumer(3)
    m = fire(net, net.initial_marking, "produce")
    assert net.marking_dict(m) == {"ready": 1, "buffer": 2, "idle": 1}
    with pytest.raises(NotEnabled) as exc:
        fire(net, m, "produce")
    assert "over its capacity 3" in str(exc.value)


def test_inhibitor_blocks_while_marked():
    net = Net("inh", [Place("a"), Place("guard"), Place("b")],
              [Transition("t", inputs=["a"], outputs=["b"], inhibitors=["guard"])],
              initial={"a": 1, "guard": 1})
    assert not is_enabled(net, net.initial_marking, "t")
    with pytest.raises(NotEnabled) as exc:
        fire(net, net.initial_marking, "t")
    assert "inhibitor place 'guard' holds 1" in str(exc.value)
    assert enabled(net, {"a": 1}) == ["t"]


def test_inhibitor_weight_is_a_threshold():
    net = Net("inh2", [Place("a"), Place("g")],
              [Transition("t", inputs=["a"], outputs=["a"], inhibitors={"g": 2})])
    assert is_enabled(net, {"a": 1, "g": 1}, "t")
    assert not is_enabled(net, {"a": 1, "g": 2}, "t")


def test_unknown_transition():
    with pytest.raises(KeyError):
        fire(mutex_net(), mutex_net().initial_marking, "fly")


def test_fire_sequence_returns_every_marking():
    net = mutex_net()
    ms = fire_sequence(net, ["enter1", "leave1", "enter2"])
    assert len(ms) == 4 and ms[0] == net.initial_marking
    assert net.marking_dict(ms[-1]) == {"idle1": 1, "crit2": 1}


@settings(max_examples=150, deadline=None)
@given(nets())
def test_firing_follows_the_incidence_matrix(net):
    m = net.initial_marking
    for t in enabled(net, m):
        j = net.transition_index[t]
        after = fire(net, m, t)
        assert list(after) == [a + c for a, c in zip(m, net.incidence[:, j])]
        assert all(k >= 0 for k in after)
        for p, k in zip(net.places, after):
            assert p.capacity is None or k <= p.capacity
