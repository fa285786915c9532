"""Trajectories and steps: synchronised trapezoids, Cartesian lines, drift-free steps."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robobk.errors import Unreachable
from robobk.kinematics import default_arm, inverse, sample_joints, spoon_pitch, spoon_position
from robobk.motion import (JointTrajectory, angles_to_steps, cartesian_line, move_steps,
                           steps_to_angles, through_poses, trapezoid)

ARM = default_arm()


def _check_limits(traj, V, A, tol=1e-6):
    t = np.linspace(traj.times[0], traj.times[-1], 2001)
    q, qd = traj.sample(t)
    assert np.all(np.abs(qd) <= V * (1 + tol) + 1e-12)
    qdd = np.gradient(qd, t, axis=0)
    # finite differences smear the acceleration steps; allow a small margin
    assert np.all(np.abs(qdd[2:-2]) <= A * 1.05 + 1e-9)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000))
def test_trapezoid_reaches_goal_within_limits_and_synchronised(seed):
    q0, q1 = sample_joints(2, seed)
    traj = trapezoid(q0, q1, samples=50)
    q, qd = traj.sample(traj.times[0])
    assert np.allclose(q, q0) and np.allclose(qd, 0)
    q, qd = traj.sample(traj.times[-1])
    assert np.allclose(q, q1) and np.allclose(qd, 0)
    _check_limits(traj, ARM.v_max, ARM.a_max)
    # synchronised: every moving joint is at the same fraction of its move
    tm = traj.times[0] + 0.37 * traj.duration
    qm, _ = traj.sample(tm)
    frac = (qm - q0) / (q1 - q0)
    assert np.allclose(frac, frac[0], atol=1e-6)


def test_trapezoid_is_time_optimal_for_the_binding_joint():
    dq = np.array([2.0, 0.0, 0.0, 0.0])
    traj = trapezoid(np.zeros(4), dq)
    V, A = ARM.v_max[0], ARM.a_max[0]
    expected = dq[0] / V + V / A  # cruise reached: T = d/V + V/A
    assert traj.duration == pytest.approx(expected)
    # with scale 0.1 (as the seed's MoveIt): slower by 1/0.1 in speed, 1/0.1 in accel
    slow = trapezoid(np.zeros(4), dq, scale=0.1)
    assert slow.duration == pytest.approx(dq[0] / (0.1 * V) + V / A)


def test_short_move_is_a_triangle():
    dq = np.array([0.0, 0.01, 0.0, 0.0])
    traj = trapezoid(np.zeros(4), dq)
    assert traj.duration == pytest.approx(2 * math.sqrt(0.01 / ARM.a_max[1]))


def test_zero_move_is_a_single_knot():
    traj = trapezoid(np.ones(4) * 0.1, np.ones(4) * 0.1)
    assert traj.duration == 0
    q, qd = traj.sample(5.0)
    assert np.allclose(q, 0.1) and np.allclose(qd, 0)


def test_joint_trajectory_validates_shape_and_times():
    with pytest.raises(ValueError):
        JointTrajectory(np.array([0.0, 1.0]), np.zeros((2, 3)))
    with pytest.raises(ValueError):
        JointTrajectory(np.array([0.0, 0.0]), np.zeros((2, 4)))


def test_through_poses_stops_at_each_pose():
    poses = [np.zeros(4), np.array([0.3, 0.4, -0.5, 0.1]), np.array([-0.2, 0.1, 0.0, 0.0])]
    traj = through_poses(poses)
    assert np.allclose(traj.start, poses[0]) and np.allclose(traj.end, poses[2])
    idx = np.flatnonzero(np.all(np.isclose(traj.q, poses[1]), axis=1))
    assert idx.size >= 1 and np.allclose(traj.qd[idx[0]], 0)


def test_cartesian_line_keeps_spoon_level_and_straight():
    p0, p1 = np.array([0.20, -0.08, 0.12]), np.array([0.26, 0.06, 0.20])
    traj = cartesian_line(p0, p1, pitch=0.0, samples=80)
    t = np.linspace(0, traj.duration, 400)
    q, _ = traj.sample(t)
    p = spoon_position(q)
    d = p1 - p0
    s = np.clip((p - p0) @ d / (d @ d), 0, 1)
    off_line = np.linalg.norm(p - (p0 + s[:, None] * d), axis=1)
    assert off_line.max() < 1e-4
    assert np.max(np.abs(spoon_pitch(q))) < 1e-3
    assert np.allclose(spoon_position(traj.end), p1, atol=1e-9)
    _check_limits(traj, ARM.v_max, ARM.a_max * 1.2)


def test_cartesian_line_out_of_reach_raises():
    with pytest.raises(Unreachable):
        cartesian_line([0.2, 0, 0.15], [0.7, 0, 0.15])


def test_steps_of_seed_defaults_and_coupling():
    s = angles_to_steps(np.array([2 * math.pi, 2 * math.pi, 0.0, 2 * math.pi]))
    assert s.tolist() == [4800, 4000, 800, 2048]  # J3 gets 0.2 x J2's 4000 steps
    q = steps_to_angles(s)
    assert np.allclose(q, [2 * math.pi, 2 * math.pi, 0.0, 2 * math.pi])


def test_steps_round_trip_within_half_a_step():
    q = sample_joints(1000, 4)
    back = steps_to_angles(angles_to_steps(q))
    motor_err = np.abs(back - q)
    step = 2 * math.pi / ARM.steps_per_rev
    assert np.all(motor_err[:, [0, 1, 3]] <= step[[0, 1, 3]] / 2 + 1e-12)
    # J3 carries its own and 0.2 x J2's rounding
    assert np.all(motor_err[:, 2] <= step[2] / 2 + 0.2 * step[1] / 2 + 1e-12)


def test_no_drift_over_a_thousand_moves():
    rng = np.random.default_rng(7)
    poses = sample_joints(1001, rng)
    total = np.zeros(4, dtype=np.int64)
    naive = np.zeros(4, dtype=np.int64)  # the seed's per-move rounding of deltas
    for a, b in zip(poses[:-1], poses[1:]):
        total += move_steps(a, b)
        d = b - a
        naive += np.rint(np.array([d[0], d[1], d[2] + 0.2 * d[1], d[3]])
                         * ARM.steps_per_rev / (2 * math.pi)).astype(np.int64)
    exact = angles_to_steps(poses[-1]) - angles_to_steps(poses[0])
    assert np.array_equal(total, exact)
    err = np.abs(steps_to_angles(angles_to_steps(poses[0]) + total) - poses[-1])
    assert np.all(err <= 2 * math.pi / ARM.steps_per_rev * 0.6)
    # the seed's scheme does drift: show it so the test can fail if ours did the same
    assert np.any(naive != exact)


def test_steps_follow_configured_microstepping(tmp_path):
    text = open(ARM.file).read().replace("microstepping: 4", "microstepping: 16")
    f = tmp_path / "arm.yaml"
    f.write_text(text)
    from robobk.kinematics import load_arm
    arm16 = load_arm(f)
    assert arm16.steps_per_rev.tolist() == [19200, 16000, 16000, 2048]
    s = angles_to_steps(np.array([math.pi, 0, 0, 0]), arm16)
    assert s[0] == 9600


def test_inverse_then_steps_for_a_reachable_target():
    q = inverse([0.25, 0.05, 0.15])
    assert np.allclose(spoon_position(steps_to_angles(angles_to_steps(q))), [0.25, 0.05, 0.15],
                       atol=1e-3)


def test_sampling_reproduces_the_analytic_profile_between_knots():
    from robobk.motion import trapezoid_timing

    q0, q1 = np.zeros(4), np.array([1.0, -0.5, 0.3, 2.0])
    traj = trapezoid(q0, q1)
    ta, T = trapezoid_timing(q1 - q0, ARM.v_max, ARM.a_max)
    t = np.linspace(0, T, 997)
    q, qd = traj.sample(t)
    v = (q1 - q0) / (T - ta)
    a = v / ta
    # independent evaluation of the three phases
    qe = np.where((t < ta)[:, None], 0.5 * a * t[:, None] ** 2,
                  np.where((t > T - ta)[:, None], (q1 - q0) - 0.5 * a * (T - t[:, None]) ** 2,
                           0.5 * a * ta ** 2 + v * (t[:, None] - ta)))
    assert np.max(np.abs(q - qe)) < 1e-12
    assert np.max(np.abs(qd)) <= np.max(np.abs(v)) + 1e-12


def test_a_trajectory_with_nan_or_infinity_is_refused():
    q0 = np.zeros(4)
    bad = np.array([np.nan, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        trapezoid(q0, bad)
    with pytest.raises(ValueError, match="finite"):
        JointTrajectory(np.array([0.0, 1.0]), np.array([q0, q0 + np.inf]))
    with pytest.raises(ValueError, match="finite"):
        JointTrajectory(np.array([0.0, 1.0]), np.array([q0, q0]), np.array([q0, bad]))
