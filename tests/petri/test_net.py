"""The Net value: validation, order, matrices, immutability."""

import numpy as np
import pytest

from petri import Net, NetValidationError, Place, Transition
from petri.examples import mutex_net, philosophers, producer_consumer


def test_order_is_declaration_order():
    net = mutex_net()
    assert net.place_names == ("idle1", "crit1", "idle2", "crit2", "lock")
    assert net.transition_names == ("enter1", "leave1", "enter2", "leave2")
    assert net.initial_marking == (1, 0, 1, 0, 1)


def test_matrices_follow_the_arcs():
    net = producer_consumer(3)
    i = net.place_index
    j = net.transition_index
    assert net.pre.shape == (4, 3)
    assert net.pre[i["ready"], j["produce"]] == 1
    assert net.post[i["buffer"], j["produce"]] == 2
    assert net.incidence[i["buffer"], j["produce"]] == 2
    assert net.incidence[i["ready"], j["produce"]] == 0
    np.testing.assert_array_equal(net.incidence, net.post - net.pre)


def test_matrices_are_read_only():
    net = mutex_net()
    with pytest.raises(ValueError):
        net.pre[0, 0] = 5


def test_net_is_immutable_and_hashable():
    net = mutex_net()
    with pytest.raises(AttributeError):
        net.name = "other"
    with pytest.raises(TypeError):
        net.initial["lock"] = 2
    assert hash(net) == hash(mutex_net())
    assert net == mutex_net()
    assert net != philosophers(2)


def test_equality_ignores_arc_order_but_not_weights():
    a = Net("n", [Place("p"), Place("q")], [Transition("t", inputs={"p": 1, "q": 1})])
    b = Net("n", [Place("p"), Place("q")], [Transition("t", inputs={"q": 1, "p": 1})])
    c = Net("n", [Place("p"), Place("q")], [Transition("t", inputs={"q": 2, "p": 1})])
    assert a == b
    assert a != c


@pytest.mark.parametrize(
    "build, fragment",
    [
        (lambda: Net("e", [], []), "at least one place"),
        (lambda: Net("d", [Place("p"), Place("p")], []), "declared twice"),
        (lambda: Net("u", [Place("p")], [Transition("t", inputs=["q"])]), "unknown place 'q'"),
        (lambda: Net("w", [Place("p")], [Transition("t", inputs={"p": 0})]), "weight 0"),
        (lambda: Net("w", [Place("p")], [Transition("t", outputs={"p": -1})]), "weight -1"),
        (lambda: Net("i", [Place("p")], [], initial={"p": -2}), "non-negative"),
        (lambda: Net("c", [Place("p", capacity=1)], [], initial={"p": 2}), "capacity 1"),
        (lambda: Net("x", [Place("p")], [Transition("p")]), "both a place and a transition"),
        (lambda: Net("k", [Place("p", capacity=0)], []), "positive integer"),
        (lambda: Net("m", [Place("p")], [], initial={"z": 1}), "unknown place 'z'"),
    ],
)
def test_invalid_nets_are_refused(build, fragment):
    with pytest.raises(NetValidationError) as exc:
        build()
    assert fragment in str(exc.value)
    assert "expected" in str(exc.value) and "found" in str(exc.value)


def test_labels_and_lookup():
    net = Net("l", [Place("a"), Place("b")],
              [Transition("t1", label="go", inputs=["a"], outputs=["b"]),
               Transition("t2", label="go", inputs=["b"], outputs=["a"]),
               Transition("t3", inputs=["a"])])
    assert net.labels == ("go",)
    assert [t.name for t in net.transitions_labelled("go")] == ["t1", "t2"]
    assert net.transition("t3").signal == "t3"


def test_marking_helpers():
    net = mutex_net()
    m = net.marking({"crit1": 1, "idle2": 1})
    assert m == (0, 1, 1, 0, 0)
    assert net.marking_dict(m) == {"crit1": 1, "idle2": 1}
    assert net.format_marking(m) == "crit1 + idle2"
    with pytest.raises(KeyError):
        net.marking({"nowhere": 1})
    with pytest.raises(ValueError):
        net.marking((1, 0))
