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
