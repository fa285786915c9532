"""SPIN agrees with our checker on the feeding net, its composition and the contest models.

SPIN and gcc are required (Debian packages spin, gcc): a missing tool fails, never skips.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from petri import Net, Place, Transition
from petri.compose import product, with_initial
from petri.examples import producer_consumer
from petri.fast import reachability_graph
from petri.io import load_net
from petri.promela import to_promela
from verification.spin import cross_check, run_spin

MODELS = Path(__file__).resolve().parents[2] / "models"
MCC = Path(__file__).resolve().parents[1] / "data" / "mcc"


def composed(k):
    nets = [load_net(MODELS / n) for n in ("feeding.net.yaml", "plant.net.yaml", "faults.net.yaml")]
    return with_initial(product(*nets), {"bowl": k})


CASES = {
    "feeding": lambda: load_net(MODELS / "feeding.net.yaml"),
    "composed-k3": lambda: composed(3),
    "producer-consumer": lambda: producer_consumer(4),
    **{m: (lambda m=m: load_net(MCC / m / "model.pnml"))
       for m in ["Philosophers-PT-000005", "TokenRing-PT-005", "SharedMemory-PT-000005",
                 "IBM319-PT-none", "Dekker-PT-010", "Peterson-PT-2"]},
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_spin_agrees(name):
    net = CASES[name]()
    g = reachability_graph(net)
    cc = cross_check(net, g.num_states, bool(g.deadlocks()),
                     bounds=list(g.place_bounds().values()), hash_bits=18, memory_mb=1024)
    assert cc["agree"], cc
    # pan also counts the step into the initial state
    assert cc["spin"]["transitions"] == g.num_edges + 1


def test_inhibitors_and_capacities_in_promela():
    net = Net("guards", [Place("a"), Place("b", capacity=2), Place("stop")],
              [Transition("fill", inputs=["a"], outputs=["a", "b"], inhibitors=["stop"]),
               Transition("halt", inputs=["a"], outputs=["stop"])], initial={"a": 1})
    text = to_promela(net)
    assert "(p2 < 1)" in text and "(p1 + 1 <= 2)" in text
    g = reachability_graph(net)
    res = run_spin(net, hash_bits=16, memory_mb=512)
    assert res["states"] == g.num_states and res["deadlock"] == bool(g.deadlocks())


def test_a_wrong_claim_is_reported_as_a_mismatch():
    net = load_net(MODELS / "feeding.net.yaml")
    cc = cross_check(net, 12, False, hash_bits=16, memory_mb=512)
    assert not cc["agree"] and cc["their_states"] == reachability_graph(net).num_states
