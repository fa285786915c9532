"""Attack a simulated meal with faults at random moments (Hypothesis).

An e-stop press, a pause request or a push on a joint arrives at a random
time of a one-bite meal.  Whatever the moment: P10–P13 hold — except that a
stalled joint, which stops following while the others go on, may disturb the
spoon's path until the robot has stopped, so a breach is allowed only within
the reaction bound after a stall — an e-stop or a stall ends in X8 with the
drives off, a pause in X1–X6 ends in X9 with the arm
at rest (in X7 it ends the meal), every u8 fired leads to X8, and the log
replays.  Every fault comes while the one-bite meal runs, so every example
asserts its outcome.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robobk.sim.person import Behaviour, PersonScript, Trigger
from robobk.plants.drake import DrakePlant, DrakePlantOptions
from robobk.config.poses import load_poses
from robobk.sim.runner import run_meal
from robobk.supervisor.replay import replay_events

PAUSABLE = {"X1", "X2", "X3", "X4", "X5", "X6"}
REACTION_S = 0.1          # plant step + supervisor period + margin
MEAL_S = 28.0             # a cooperative one-bite meal lasts about 34 s: faults come before its end


@pytest.fixture(scope="module")
def plant():
    return DrakePlant(options=DrakePlantOptions(camera=False), q0=load_poses()["home"])


def handled(result, source):
    """``(record, place before)`` of the first event from ``source``."""
    before = "X0"
    for r in result.supervisor.log.records:
        if r["kind"] in ("fire", "reject") and r["event"]["source"] == source:
            return r, before
        if "marking" in r and r["kind"] != "reject":
            before = next(iter(r["marking"]))
    return None, None


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(kind=st.sampled_from(["press_estop", "ask_pause", "overload"]),
       at=st.floats(0.5, MEAL_S), joint=st.sampled_from(["J2", "J3"]))
def test_a_fault_at_any_moment_is_handled_safely(plant, kind, at, joint):
    act = Behaviour(kind, Trigger(at_s=at), duration_s=3.0 if kind == "overload" else None,
                    joint=joint, torque_Nm=4.0)
    r = run_meal(bites=1, person=PersonScript(name=kind, behaviours=[act]), camera=False,
                 plant=plant, max_sim_s=80.0)
    s = r.summary
    stalls = [f["t"] for f in s["faults"] if f["event"] == "stall"]
    for v in s["violations"]:
        assert stalls and 0 <= v["t"] - stalls[0] <= REACTION_S, s["violations"]
    for t in r.supervisor.fired:
        if t.startswith("u8_"):
            # the stop (the from_X* places only remember where the hold place was entered from)
            outs = r.supervisor.net.transition(t).outputs
            assert [p for p, _ in outs if not p.startswith("from_")] == ["X8"], outs
    if kind == "press_estop":
        # the net has a u8 arc from every place: whatever the place, the stop latches
        rec, where = handled(r, "plant:estop_pressed")
        assert rec is not None and rec["kind"] == "fire" and rec["transition"] == f"u8_{where}_X8"
        assert s["final_place"] == "X8" and not s["drives_enabled"]
    elif kind == "overload":
        # 4 N·m exceeds every motor's capacity: a powered joint slips whatever it is doing
        assert stalls and s["faults"][0]["data"]["joint"] == joint
        rec, where = handled(r, "plant:stall")
        assert rec is not None and rec["transition"] == f"u8_{where}_X8"
        assert s["final_place"] == "X8" and not s["drives_enabled"]
    else:
        rec, where = handled(r, "plant:pause_requested")
        assert rec is not None
        if where in PAUSABLE:           # motion held, drives on, a person confirms
            assert rec["transition"] == f"u10_{where}_X9"
            assert s["final_place"] == "X9" and not r.plant.joint_state().moving
        else:                           # X7: u10 means "meal over"; the robot parks in X0
            assert where == "X7" and rec["transition"] == "u10_X7_X0"
            assert s["final_place"] == "X0" and s["drives_enabled"]
    assert replay_events(r.supervisor.log.records, r.supervisor.net).ok
