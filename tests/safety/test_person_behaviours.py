"""Each scripted person behaviour ends in the state the feeding net prescribes.

Whole simulated meals (supervisor + Drake plant + person), no rendering: the
camera's ground truth stands in for vision.  Every run must keep P10-P13.
"""

from __future__ import annotations

import pytest

from robobk.sim.runner import run_meal


def fired(result):
    return [(r["transition"], r["event"]["source"]) for r in result.supervisor.log.records
            if r["kind"] == "fire"]


@pytest.fixture(scope="module")
def meals():
    cache = {}

    def get(person, bites=1):
        key = (person, bites)
        if key not in cache:
            cache[key] = run_meal(bites=bites, person=person, camera=False)
        return cache[key]

    return get


def check_safe(r):
    s = r.summary
    assert s["violations"] == [], s["violations"]
    assert s["safety_verdict"] == "pass"


def test_a_cooperative_person_takes_every_bite(meals):
    r = meals(None, bites=2)
    check_safe(r)
    s = r.summary
    assert s["bites_delivered"] == 2 and s["final_place"] == "X0"
    assert s["trail"] == ["X0", "X1", "X2", "X3", "X4", "X5", "X6", "X7",
                          "X1", "X2", "X3", "X4", "X5", "X6", "X7", "X0"]
    assert ("u6_X6_X7", "action:X6") in fired(r) and ("u10_X7_X0", "action:X7") in fired(r)
    assert 0.02 < s["min_mouth_distance_m"] < 0.06
    assert 0 < s["peak_speed_near_face_mps"] <= 0.05


def test_turning_away_fails_the_face_search_then_the_meal_goes_on(meals):
    r = meals("turn_away")
    check_safe(r)
    f = fired(r)
    assert ("u11_X4_X10", "timeout:X4") in f
    assert ("u7_X10_X1", "action:X10") in f
    assert r.summary["bites_delivered"] == 1 and r.summary["final_place"] == "X0"


def test_leaving_the_view_ends_in_no_objects_then_stop(meals):
    r = meals("leave")
    check_safe(r)
    f = fired(r)
    assert ("u11_X4_X10", "timeout:X4") in f and ("u10_X10_X0", "timeout:X10") in f
    assert r.summary["bites_delivered"] == 0 and r.summary["final_place"] == "X0"


def test_estop_mid_approach_latches_x8_with_the_drives_off(meals):
    r = meals("estop")
    check_safe(r)
    assert ("u8_X5_X8", "plant:estop_pressed") in fired(r)
    s = r.summary
    assert s["final_place"] == "X8" and s["drives_enabled"] is False
    assert s["bites_delivered"] == 0
    assert not r.plant.joint_state().moving


def test_pause_mid_scoop_holds_in_x9(meals):
    r = meals("pause")
    check_safe(r)
    assert ("u10_X3_X9", "plant:pause_requested") in fired(r)
    s = r.summary
    assert s["final_place"] == "X9" and not r.plant.joint_state().moving
    stops = [e for e in r.supervisor.plant_events if e.name == "move_stopped"]
    assert stops and stops[0].data["reason"] == "stop"      # decelerated, not halted


def test_a_stall_stops_the_robot_in_x8_with_the_drives_off(meals):
    r = meals("stall")
    check_safe(r)
    assert ("u8_X4_X8", "plant:stall") in fired(r)
    s = r.summary
    assert s["final_place"] == "X8" and s["drives_enabled"] is False
    assert s["faults"][0]["event"] == "stall" and s["faults"][0]["data"]["joint"] == "J2"


def _contact_ends_the_meal(r):
    check_safe(r)
    s = r.summary
    assert s["final_place"] == "X8" and s["drives_enabled"] is False and s["bites_delivered"] == 0
    u8 = [src for t, src in fired(r) if t.startswith("u8_X6_")]
    assert u8 in (["plant:collision"], ["plant:fault"]), fired(r)
    # the log names the cause: the head against the spoon's bowl, and the cell's force
    named = [(rec["name"], rec["data"]) for rec in r.supervisor.log.records
             if rec["kind"] == "plant" and rec["name"] in ("collision", "fault")]
    assert any(n == "collision" and any("spoon_bowl" in a and "person::head" in b
                                        for a, b in d["pairs"]) for n, d in named), named
    contact = [d for n, d in named if n == "fault" and d["code"] == "CONTACT"]
    assert contact and contact[0]["force_n"] < -contact[0]["limit_n"], named
    return contact[0]


def test_a_lunge_at_the_held_spoon_ends_in_u8_with_the_contact_in_the_log(meals):
    _contact_ends_the_meal(meals("lunge"))


def test_leaning_into_the_held_spoon_ends_in_u8_with_the_contact_in_the_log(meals):
    _contact_ends_the_meal(meals("lean"))
