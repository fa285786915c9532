"""docs/build.md's figures are what the model gives: the torque table that chooses the motors
(Drake inverse dynamics along the meal's trajectories, as ``robobk verify-model`` computes
them), the largest payload, and the Vref table (Vref = I_max × 8 × R_s)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from robobk.config.poses import pose_sequence
from robobk.config.scenario import default_scenario
from robobk.kinematics import default_arm
from verification.model.checks_loads import _payload_limit, drake_torques
from verification.model.trajectories import feeding_approach, named_pose_tour, sample_moves

BUILD = Path(__file__).resolve().parents[2] / "docs" / "build.md"


@pytest.fixture(scope="module")
def loads():
    arm, sc = default_arm(), default_scenario()
    names, poses = pose_sequence(scenario=sc)
    moves = list(named_pose_tour(names, poses, arm, sc)) + list(feeding_approach(poses, arm, sc))
    _, q, qd, qdd, _ = sample_moves(moves, sc.checks.trajectory_samples)
    t0 = drake_torques(q, qd, qdd, arm, sc, 0.0)
    g1 = drake_torques(q, qd, qdd, arm, sc, 1.0) - t0
    wmax = _payload_limit(t0, g1, arm.torque_capacity)[0]
    peak = lambda w: np.max(np.abs(t0 + w * g1), axis=0)  # noqa: E731
    return sc.checks.payload_N, wmax, peak


def _row(text, name):
    m = re.search(rf"^\| {name} \|(.*)$", text, re.M)
    assert m, f"docs/build.md: no table row for {name}"
    return [float(x) for x in re.findall(r"(\d+\.\d+) N·m", m[1])]


def test_the_torque_table_is_the_models(loads):
    W, wmax, peak = loads
    text = BUILD.read_text()
    assert f"| at {wmax:.3f} N (the largest payload, bound by J4) |" in text
    assert f"peak torque needed, {W:g} N spoon" in text
    for j, name in enumerate(("J1 column", "J2 shoulder", "J3 elbow", "J4 spoon")):
        got = _row(text, re.escape(name))
        want = [round(float(peak(W)[j]), 3), round(float(peak(wmax)[j]), 3)]
        assert got == pytest.approx(want, abs=0.0015), (name, got, want)


def test_the_vref_table_follows_the_formula():
    text = BUILD.read_text()
    rows = re.findall(r"^\| (J\d) \| 42BYGH\d+ \| [\d.]+ A \| ([\d.]+) A[^|]* \| ([\d.]+) V \| ([\d.]+) V \|$",
                      text, re.M)
    assert [r[0] for r in rows] == ["J1", "J2", "J3"], rows
    for _, amps, v068, v100 in rows:
        assert float(v068) == pytest.approx(float(amps) * 8 * 0.068, abs=0.005)
        assert float(v100) == pytest.approx(float(amps) * 8 * 0.1, abs=0.005)
