"""The Plant protocol's semantics (robobk/plants/base.py), held by every plant alike.

One suite, parametrised over the ideal plant, the Drake plant and SerialPlant on the real
firmware in simavr: what the supervisor relies on must not depend on which plant it drives.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from robobk.config.poses import load_poses
from robobk.kinematics import default_arm
from robobk.motion import trapezoid
from robobk.plants import CameraFrame, Plant

KINDS = ["ideal", "drake", "serial"]
ARM = default_arm()                  # the arm is not part of the protocol: the default one
ENDS = {"move_done", "move_stopped", "move_cancelled", "move_rejected"}


@pytest.fixture(scope="module", params=KINDS)
def plant(request):
    home = load_poses()["home"]
    if request.param == "ideal":
        from robobk.plants.ideal import IdealPlant

        p = IdealPlant(q0=home)
    elif request.param == "drake":
        from robobk.plants.drake import DrakePlant, DrakePlantOptions
        from robobk.sim.person import PersonScript

        p = DrakePlant(person=PersonScript(), options=DrakePlantOptions(camera=False), q0=home)
    else:
        from robobk.plants.serial import SerialPlant

        # the default options: homed at the switches, no parking move to the home pose
        # (the firmware runs in real time; a loaded host makes a long park time out)
        p = SerialPlant("sim")
    yield p
    p.close()


def _until(plant, names, move_id=None, timeout=30.0):
    """Advance plant time until an event named in ``names`` (for ``move_id``) arrives."""
    seen = []
    t0 = plant.now()
    while plant.now() - t0 < timeout:
        plant.advance(0.02)
        seen += plant.events()
        if any(e.name in names and (move_id is None or e.data.get("move_id") == move_id)
               for e in seen):
            return seen
    raise AssertionError(f"none of {names} within {timeout} s of plant time: {seen}")


def _ends(events, move_id):
    return [e.name for e in events if e.name in ENDS and e.data.get("move_id") == move_id]


def _q(plant):
    return np.array(plant.joint_state().q)


def test_is_a_plant_with_four_joints_and_drives_on(plant):
    from .plant_protocol import protocol_mismatches

    assert isinstance(plant, Plant) and protocol_mismatches(plant) == []
    st = plant.joint_state()
    assert len(st.q) == len(st.qd) == 4 and st.drives_enabled and plant.drives_enabled
    json.dumps(plant.snapshot())                      # the log takes it as it is
    frame = plant.camera_frame()
    assert frame is None or isinstance(frame, CameraFrame)


def test_advance_lets_plant_time_pass(plant):
    t0 = plant.now()
    plant.advance(0.1)
    t1 = plant.now()
    assert t1 - t0 >= 0.1 - 1e-9
    assert plant.joint_state().time >= t1 - 1e-9


def test_a_move_returns_at_once_and_ends_with_move_done_at_its_target(plant):
    q0 = _q(plant)
    q1 = q0 + np.radians([4.0, -3.0, 5.0, 8.0])
    t0 = plant.now()
    mid = plant.move(trapezoid(q0, q1, ARM), tag="conformance")
    assert plant.now() - t0 < 0.5 and plant.joint_state().moving     # non-blocking
    ev = _until(plant, ENDS, mid)
    done = [e for e in ev if e.data.get("move_id") == mid]
    assert [e.name for e in done] == ["move_done"]
    assert done[0].data["tag"] == "conformance"
    plant.advance(0.05)
    st = plant.joint_state()
    assert not st.moving
    assert np.allclose(st.q, q1, atol=2e-3)           # a stepper lands on a whole step


def test_a_new_move_cancels_the_one_in_progress(plant):
    q0 = _q(plant)
    first = plant.move(trapezoid(q0, q0 + np.radians([25.0, 0.0, 0.0, 0.0]), ARM))
    plant.advance(0.2)
    assert plant.joint_state().moving
    q_mid = _q(plant)
    second = plant.move(trapezoid(q_mid, q0, ARM), tag="back")
    ev = plant.events() + _until(plant, ENDS, second)
    assert _ends(ev, first) == ["move_cancelled"]
    assert _ends(ev, second) == ["move_done"]
    plant.advance(0.05)
    assert np.allclose(_q(plant), q0, atol=2e-3)


def test_stop_ends_the_move_and_keeps_the_drives_on(plant):
    q0 = _q(plant)
    mid = plant.move(trapezoid(q0, q0 + np.radians([0.0, 0.0, 0.0, 40.0]), ARM))
    plant.advance(0.2)
    plant.stop()
    ev = _until(plant, ENDS, mid)
    assert _ends(ev, mid) == ["move_stopped"]
    plant.advance(0.5)
    plant.events()
    st = plant.joint_state()
    assert not st.moving and st.drives_enabled
    assert abs(st.q[3] - q0[3]) < np.radians(40.0) - 1e-3   # it did not go all the way


def test_estop_disables_the_drives_and_moves_are_rejected_until_enabled(plant):
    q0 = _q(plant)
    mid = plant.move(trapezoid(q0, q0 + np.radians([20.0, 0.0, 0.0, 0.0]), ARM))
    plant.advance(0.2)
    plant.estop()
    ev = plant.events()
    assert _ends(ev, mid) == ["move_stopped"]
    assert not plant.drives_enabled and not plant.joint_state().drives_enabled
    q_halt = _q(plant)
    refused = plant.move(trapezoid(q_halt, q0, ARM))
    plant.advance(0.2)
    assert _ends(plant.events(), refused) == ["move_rejected"]
    assert np.allclose(_q(plant), q_halt, atol=1e-9)   # nothing moved
    plant.enable_drives()
    assert plant.drives_enabled
    q_now = _q(plant)
    again = plant.move(trapezoid(q_now, q_now + np.radians([0.0, 0.0, 0.0, 5.0]), ARM))
    assert _ends(_until(plant, ENDS, again), again) == ["move_done"]


def test_events_are_drained_oldest_first(plant):
    q0 = _q(plant)
    a = plant.move(trapezoid(q0, q0 + np.radians([0.0, 0.0, 0.0, 3.0]), ARM))
    plant.advance(0.05)
    b = plant.move(trapezoid(_q(plant), q0, ARM))
    ev = plant.events() + _until(plant, ENDS, b)
    ends = [(e.name, e.data["move_id"]) for e in ev if e.name in ENDS]
    assert ends == [("move_cancelled", a), ("move_done", b)]
    times = [e.time for e in ev]
    assert times == sorted(times)
    plant.advance(0.05)
    assert [e for e in plant.events() if e.name in ENDS] == []   # drained
