"""``robobk jog``: joint jogs and named poses within the meal's limits, refusals that move
nothing, taught poses that round-trip through the pose file; on the ideal plant (the
session is the command's, the plant below it)."""

from __future__ import annotations

import io

import numpy as np
import pytest

from robobk.commands.jog import JogSession
from robobk.config.poses import load_poses
from robobk.config.scenario import default_scenario
from robobk.errors import PlantFault, RobobkError
from robobk.kinematics import default_arm
from robobk.plants.ideal import IdealPlant

ARM = default_arm()
POSES = load_poses(scenario=default_scenario())


def _session(clear=lambda a, b: None, teach=None):
    plant = IdealPlant(q0=POSES["home"])
    out = io.StringIO()
    return plant, out, JogSession(plant, ARM, dict(POSES), clear, 0.25, teach, out)


def test_jogs_move_within_the_limits_and_refuse_beyond(tmp_path):
    plant, out, s = _session()
    s.run(["J1 +5", "J2 +30", "where", "J9 1", "J1 five", "go nowhere"])
    q = np.degrees(plant.joint_state().q)
    assert q == pytest.approx(np.degrees(POSES["home"]) + [5, 0, 0, 0])   # J2 +30: 150 > 144
    text = out.getvalue()
    assert "J1 +5 deg: at [5.00, 120.00, -150.00, 30.00] deg" in text
    assert "refused (line 2): J2 +30 deg: expected J2 within -144..144 deg" in text
    assert "found 150.0 deg; nothing moved" in text
    assert text.count("refused") == 4


def test_a_move_the_scene_check_refuses_does_not_start():
    def clear(a, b):
        raise RobobkError("expected 1 mm of clearance along the move, found -3.0 mm")

    plant, out, s = _session(clear=clear)
    s.run(["go detect"])
    assert np.allclose(plant.joint_state().q, POSES["home"]) and "clearance" in out.getvalue()


def test_taught_poses_round_trip(tmp_path):
    teach = tmp_path / "poses.yaml"
    plant, out, s = _session(teach=teach)
    s.run(["go detect", "J1 -12.5", "teach above_plate", "J2 -3", "teach above_plate_2"])
    taught = load_poses(teach)
    assert np.degrees(taught["above_plate"]) == pytest.approx(
        np.degrees(POSES["detect"]) + [-12.5, 0, 0, 0], abs=1e-3)
    assert np.degrees(taught["above_plate_2"]) == pytest.approx(
        np.degrees(POSES["detect"]) + [-12.5, -3, 0, 0], abs=1e-3)
    assert set(POSES) <= set(taught)               # the shipped poses are kept
    s.run(["go above_plate"])                       # a taught pose is a named pose at once
    assert np.degrees(plant.joint_state().q) == pytest.approx(np.degrees(taught["above_plate"]))


def test_a_fault_ends_the_session():
    plant, out, s = _session()
    plant.inject("estop_pressed", source="pin")
    with pytest.raises(PlantFault, match="estop_pressed"):
        s.run(["J1 +5"])
