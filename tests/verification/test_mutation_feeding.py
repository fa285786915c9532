"""Mutation tests: for each of P1-P7, a mutated feeding net in which exactly that property fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from petri import Transition, fire_sequence, is_enabled
from petri.io import load_net
from verification.netcheck import verify_net
from verification.properties import load_properties

ROOT = Path(__file__).resolve().parents[2]
NET = ROOT / "models" / "feeding.net.yaml"
PROPS = ROOT / "models" / "feeding.properties.yaml"


def _edit(net, drop=(), add=(), redirect=None, places=()):
    from petri import Place

    trs = [t for t in net.transitions if t.name not in drop]
    if redirect:
        trs = [Transition(t.name, label=t.label, inputs=t.inputs, outputs=redirect[t.name],
                          description=t.description) if t.name in redirect else t for t in trs]
    trs += list(add)
    return net.replace(transitions=trs, places=list(net.places) + [Place(p) for p in places])


def mutants():
    base = load_net(NET)
    return {
        # the token leaves X0-X10 for a new place on the way back from "no objects"
        "P1": _edit(base, redirect={"u7_X10_X1": {"X11": 1}}, places=["X11"],
                    add=[Transition("u12_X11_X1", label="u12", inputs=["X11"], outputs=["X1"]),
                         Transition("u8_X11_X8", label="u8", inputs=["X11"],
                                    outputs=["X8", "from_X8"])]),
        # no emergency stop while approaching the face
        "P2": _edit(base, drop=["u8_X5_X8"]),
        # the start button restarts the food search straight from the e-stop
        "P3": _edit(base, add=[Transition("u1_X8_X1", label="u1", inputs=["X8", "from_X8"],
                                          outputs=["X1"])]),
        # nobody can confirm: X9 never returns home
        "P4": _edit(base, drop=["u1_X9_X0"]),
        # a face found while still searching for food
        "P5": _edit(base, add=[Transition("u4_X1_X5", label="u4", inputs=["X1"], outputs=["X5"])]),
        # the bite never completes
        "P6": _edit(base, redirect={"u6_X6_X7": {"X6": 1}}),
        # pausing during the grasp carries on to the face search
        "P7": _edit(base, redirect={"u10_X3_X9": {"X4": 1}}),
    }


MUTANTS = mutants()


def test_the_reference_net_satisfies_every_property():
    net = load_net(NET)
    rep = verify_net(net, load_properties(PROPS, net))
    assert [r["id"] for r in rep["properties"] if not r["holds"]] == []


#: the timed properties (T1-T6) a mutant breaks as well: without u8 in X5 a stop pressed there
#: never reaches X8 (T1); with X6 never left the spoon waits at the face for ever (T3, T4)
TIMED_TOO = {"P2": ["T1"], "P6": ["T3", "T4"]}


@pytest.mark.parametrize("pid", sorted(MUTANTS))
def test_mutant_fails_exactly_its_property(pid):
    net = MUTANTS[pid]
    rep = verify_net(net, load_properties(PROPS, net))
    failing = [r for r in rep["properties"] if not r["holds"] and not r.get("timed")]
    assert [r["id"] for r in failing] == [pid]
    assert [r["id"] for r in rep["properties"] if not r["holds"] and r.get("timed")] == \
        TIMED_TOO.get(pid, [])
    row = failing[0]
    trace = row["trace"]
    if pid == "P6":
        # an existential property: its failure is universal, no finite path shows more
        assert trace == []
        return
    assert trace, "a failed property must come with a trace"
    marks = fire_sequence(net, trace)  # the trace replays on the mutant
    # the state places (a from_X* place remembers where X9 was entered from)
    last = {p: k for p, k in net.marking_dict(marks[-1]).items() if not p.startswith("from_")}
    if pid == "P1":
        assert last == {"X11": 1}
        assert row["structural_invariant"] is False
    elif pid == "P2":
        assert last == {"X5": 1}
        assert not any(is_enabled(net, marks[-1], t.name) for t in net.transitions_labelled("u8"))
    elif pid == "P3":
        assert trace == ["u8_X0_X8", "u1_X8_X1"] and last == {"X1": 1}
    elif pid == "P4":
        assert last in ({"X8": 1}, {"X9": 1})  # from there X0 is out of reach
    elif pid == "P5":
        assert trace == ["u1_X0_X1", "u4_X1_X5"]
    elif pid == "P7":
        assert trace[-1] == "u10_X3_X9" and last == {"X4": 1}
