"""SerialPlant's host-side checks of a move, on a stand-in link (no firmware): what it refuses
is refused before a single MOVE frame is sent."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.hardware import Alarm, Command, State
from robobk.motion import JointTrajectory, angles_to_steps, trapezoid
from robobk.plants import serial as serial_mod
from robobk.plants.serial import SerialPlant, SerialPlantOptions


class FakeLink:
    """Answers every command like an idle, homed, enabled controller; records them."""

    def __init__(self, port, **kwargs):
        self.sent: list[tuple] = []
        self.stats = {}
        self.pos = [0, 0, 0, 0]
        self._id = 0

    def add_listener(self, fn):
        pass

    def command(self, cmd, *args, check=True):
        self.sent.append((Command(cmd), args))
        if cmd == Command.STATUS:
            return {"flags": 1, "alarm": Alarm.NONE, "state": State.IDLE, "homed": 0x0F,
                    "queue": 0, **{f"pos{i}": self.pos[i] for i in range(4)}}
        if cmd == Command.MOVE:
            self._id += 1
            return {"id": self._id}
        return {}

    def close(self):
        pass


@pytest.fixture
def plant(monkeypatch):
    monkeypatch.setattr(serial_mod, "Link", FakeLink)
    p = SerialPlant("fake", options=SerialPlantOptions(home_on_start=False))
    p.link.pos = [int(s) for s in angles_to_steps(np.radians([0.0, 30.0, -60.0, 0.0]), p.arm)]
    p._poll()
    p.link.sent.clear()
    yield p
    p.close()


def _moves(plant):
    return [a for c, a in plant.link.sent if c == Command.MOVE]


def test_every_knot_of_a_move_is_held_to_the_joint_limits(plant):
    q0 = np.array(plant.joint_state().q)
    assert plant.arm.within_limits(q0)
    for knot in (1, 7, 19):               # next to either end, and one no MOVE would target
        for joint in range(4):
            q = np.repeat(q0[None], 21, axis=0)
            q[knot, joint] = plant.arm.upper[joint] + 0.02
            mid = plant.move(JointTrajectory(np.linspace(0.0, 2.0, 21), q))
            assert [(e.name, e.data["reason"]) for e in plant.events()
                    if e.data.get("move_id") == mid] == [("move_rejected", "joint limit")], \
                (knot, joint)
            assert _moves(plant) == [], (knot, joint)
    # the same trajectory inside the limits is sent
    q = np.repeat(q0[None], 21, axis=0)
    q[7, 1] = q0[1] + 0.05
    plant.move(JointTrajectory(np.linspace(0.0, 2.0, 21), q))
    assert _moves(plant)


def test_a_move_beyond_the_limits_at_its_end_sends_nothing(plant):
    q0 = np.array(plant.joint_state().q)
    q1 = q0.copy()
    q1[3] = plant.arm.lower[3] - 0.1
    mid = plant.move(trapezoid(q0, q1, plant.arm))
    assert [e.name for e in plant.events() if e.data.get("move_id") == mid] == ["move_rejected"]
    assert _moves(plant) == []


def _governed_approach_and_retract():
    """The feeding line to the mouth (X5) and the retract from it (X7), as the meal plans
    and governs them for the default scenario's mouth."""
    from types import SimpleNamespace

    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario, mouth_position
    from robobk.feeding.actions import ApproachMouth, Meal, Retract, load_feeding_params
    from robobk.plants.ideal import IdealPlant
    from robobk.sim.perception import FaceDetection, SimulatedPerception

    m = Meal(bites=1, poses=load_poses(), scenario=default_scenario(),
             params=load_feeding_params(), perception=SimulatedPerception())
    m.face = FaceDetection(320.0, 240.0, (0.0, 0.0), 0.2, tuple(mouth_position()))
    line = ApproachMouth(m).plan(None)[1]
    back = Retract(m).plan(SimpleNamespace(plant=IdealPlant(q0=line.end)))[0]
    return m, {"approach": line, "retract": back}


@pytest.mark.parametrize("name", ["approach", "retract"])
def test_the_firmware_cruise_of_a_governed_move_stays_under_the_governed_speed(plant, name):
    """Each MOVE runs on the firmware as a straight line in step space at L / duration at
    most: along every such chord the spoon must stay under the speed the governor aims for
    near the face (the twin of `robobk run --port sim` measured 0.051 m/s in the retract
    when the caps were read off rounded step counts)."""
    from robobk.kinematics import spoon_position
    from robobk.motion import steps_to_angles

    meal, trajs = _governed_approach_and_retract()
    traj = trajs[name]
    assert traj.duration > 0
    plant.move(traj)
    moves = _moves(plant)
    assert len(moves) > 1                          # a governed move is split into segments
    limit = meal.params.near_face_speed_mps
    prev = angles_to_steps(traj.q[0], plant.arm).astype(float)
    u = np.linspace(0.0, 1.0, 101)[:, None]
    peak = 0.0
    for *target, ms in moves:
        target = np.array(target, dtype=float)
        L = float(np.linalg.norm(target - prev))
        if L > 0:
            assert ms > 0
            cruise = L * 1000.0 / ms                # steps/s: the firmware's cap for this MOVE
            p = spoon_position(steps_to_angles(prev + (target - prev) * u, plant.arm), plant.arm)
            per_step = np.linalg.norm(np.diff(p, axis=0), axis=1) / (L / (len(u) - 1))
            peak = max(peak, float(per_step.max()) * cruise)
        prev = target
    assert np.allclose(prev, angles_to_steps(traj.q[-1], plant.arm))
    assert 0.5 * limit < peak <= limit * 1.001, (name, peak)
