"""Small named nets for tests, docs and benchmarks (like networkx's ``cycle_graph``).

Examples
--------
>>> from petri.statespace import explore
>>> explore(philosophers(3)).num_states
27
>>> explore(mutex_net()).deadlocks()
[]
"""

from __future__ import annotations

from .net import Net, Place, Transition

__all__ = ["toggle_net", "mutex_net", "philosophers", "producer_consumer", "counter_net"]


def toggle_net() -> Net:
    """Two places and one token moving between them (2 states, 2 edges)."""
    return Net("toggle", [Place("idle"), Place("busy")],
               [Transition("start", inputs=["idle"], outputs=["busy"]),
                Transition("finish", inputs=["busy"], outputs=["idle"])],
               initial={"idle": 1})


def mutex_net() -> Net:
    """Two processes sharing one lock: 3 states, no deadlock, safe."""
    places = [Place("idle1"), Place("crit1"), Place("idle2"), Place("crit2"), Place("lock")]
    trans = [
        Transition("enter1", inputs=["idle1", "lock"], outputs=["crit1"]),
        Transition("leave1", inputs=["crit1"], outputs=["idle1", "lock"]),
        Transition("enter2", inputs=["idle2", "lock"], outputs=["crit2"]),
        Transition("leave2", inputs=["crit2"], outputs=["idle2", "lock"]),
    ]
    return Net("mutex", places, trans, initial={"idle1": 1, "idle2": 1, "lock": 1})


def philosophers(n: int) -> Net:
    """Dining philosophers as in the Model Checking Contest (``Philosophers-PT-n``).

    Each philosopher ``i`` thinks, takes the left fork (``Catch1``) or the
    right fork (``Catch2``) first, eats, and releases both.  The net has
    ``5n`` places and ``5n`` transitions, ``3**n`` reachable markings for the
    contest's instances, and two deadlocks (everybody holds one fork).
    """
    if n < 2:
        raise ValueError(f"philosophers(n) expects n >= 2, found {n}")
    places, trans = [], []
    for i in range(1, n + 1):
        places += [Place(f"Think_{i}"), Place(f"Fork_{i}"), Place(f"Catch1_{i}"),
                   Place(f"Catch2_{i}"), Place(f"Eat_{i}")]
    for i in range(1, n + 1):
        left, right = f"Fork_{i}", f"Fork_{i % n + 1}"
        trans += [
            Transition(f"FF1a_{i}", inputs=[f"Think_{i}", left], outputs=[f"Catch1_{i}"]),
            Transition(f"FF1b_{i}", inputs=[f"Think_{i}", right], outputs=[f"Catch2_{i}"]),
            Transition(f"FF2a_{i}", inputs=[f"Catch1_{i}", right], outputs=[f"Eat_{i}"]),
            Transition(f"FF2b_{i}", inputs=[f"Catch2_{i}", left], outputs=[f"Eat_{i}"]),
            Transition(f"End_{i}", inputs=[f"Eat_{i}"], outputs=[f"Think_{i}", left, right]),
        ]
    initial = {f"Think_{i}": 1 for i in range(1, n + 1)} | {f"Fork_{i}": 1 for i in range(1, n + 1)}
    return Net(f"philosophers-{n}", places, trans, initial)


def producer_consumer(k: int = 3) -> Net:
    """A producer and a consumer over a buffer of capacity ``k`` (weights, counters).

    The producer puts two items at a time into a buffer of capacity ``k``;
    the consumer takes one at a time.  Not safe for ``k >= 2``; bounded by the capacity.
    """
    places = [Place("ready"), Place("buffer", capacity=k), Place("idle"), Place("busy")]
    trans = [
        Transition("produce", inputs=["ready"], outputs={"ready": 1, "buffer": 2}),
        Transition("consume", inputs=["buffer", "idle"], outputs=["busy"]),
        Transition("done", inputs=["busy"], outputs=["idle"]),
    ]
    return Net(f"producer-consumer-{k}", places, trans, initial={"ready": 1, "idle": 1})


def counter_net() -> Net:
    """An unbounded net: ``tick`` adds a token to ``count`` forever."""
    return Net("counter", [Place("clock"), Place("count")],
               [Transition("tick", inputs=["clock"], outputs=["clock", "count"])],
               initial={"clock": 1})
