"""A person who lunges or leans into the spoon, on the Drake plant: the head comes to the spoon
and presses it, the load cell reads the push, and beyond the contact limit the plant halts
with the drives off (CONTACT); P12 judges the arm, which held still, not the person."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.config.poses import load_poses
from robobk.plants.drake import DrakePlant, DrakePlantOptions
from robobk.sim.person import Behaviour, PersonScript, Trigger

#: the spoon held this far in front of the mouth, as at the stand-off (models/scenario.yaml)
STAND_OFF_M = 0.067


@pytest.fixture(scope="module")
def plant():
    p = DrakePlant(options=DrakePlantOptions(camera=False), q0=load_poses()["home"])
    yield p
    p.close()


def _held_in_front(plant, speed, push, at=0.1, duration=1.0, off=STAND_OFF_M):
    from robobk.kinematics import inverse

    target = plant._mouth_W0 + np.array([-off, 0.0, 0.0])
    q = np.array(inverse(target, 0.0, plant.scenario.feeding.elbow, plant.arm), float)
    plant.reset(q, PersonScript(behaviours=[
        Behaviour("lunge", Trigger(at_s=at), duration_s=duration, speed_mps=speed, push_n=push)]))
    plant.spoon_loaded = True
    plant.advance(0.02)
    plant.events()


def _run(plant, until):
    evs, q_halt = [], None
    while plant.now() < until:
        plant.advance(0.02)
        for e in plant.events():
            evs.append(e)
        if q_halt is None and not plant.drives_enabled:
            q_halt = plant.q.copy()
    return evs, q_halt


def test_a_lunge_at_the_held_spoon_halts_on_the_contact_and_p12_blames_no_one(plant):
    _held_in_front(plant, speed=0.3, push=20.0)
    q0 = plant.q.copy()
    evs, q_halt = _run(plant, 0.6)
    faults = [e for e in evs if e.name == "fault"]
    assert [f.data["code"] for f in faults] == ["CONTACT"], evs
    assert faults[0].data["force_n"] < -plant._limits.contact_limit_n
    assert not plant.drives_enabled and np.array_equal(plant.q, q0)   # the arm never moved
    # the person keeps pressing with the push it lunged with, the cell reads it
    assert plant.load_reading().newtons == pytest.approx(0.098 - 20.0, abs=0.5)
    # 0.3 m/s over the gap from the stand-off: the contact 0.1-0.2 s after the onset
    assert 0.1 < faults[0].time - 0.1 < 0.2
    assert plant.monitor.ok, plant.monitor.violations         # inside the keep-out: the head's
    assert plant.monitor.min_mouth_distance_m < plant._limits.keepout_m


def test_a_light_lean_is_read_as_a_push_but_is_no_contact_fault(plant):
    _held_in_front(plant, speed=0.05, push=2.0, duration=3.0)
    evs, _ = _run(plant, 1.8)
    assert not [e for e in evs if e.name == "fault"] and plant.drives_enabled
    assert "collision" in [e.name for e in evs]               # the lips touch: the net's u8
    assert plant.load_reading().newtons == pytest.approx(0.098 - 2.0, abs=0.2)


def test_a_lunge_at_a_spoon_out_of_reach_comes_back_without_touching(plant):
    _held_in_front(plant, speed=0.3, push=20.0, duration=0.5, off=0.13)
    evs, _ = _run(plant, 0.4)
    assert plant.person.lunge_s == pytest.approx(plant.person.script.behaviours[0].reach_m)
    evs2, _ = _run(plant, 1.2)
    assert not plant.person.lunging and plant.person.lunge_s == 0.0
    assert not [e for e in evs + evs2 if e.name in ("fault", "collision")]
    assert plant.drives_enabled
