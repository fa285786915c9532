"""The runtime safety monitor: each of P10-P13 holds on a sound sample and fails on a bad one."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robobk.safety import SafetyLimits, SafetyMonitor, Sample

LOWER = np.radians([-180.0, -144.0, -155.0, -180.0])
UPPER = -LOWER
CAP = np.array([2.16, 1.26, 2.475, 0.04])
MOUTH = np.array([0.25, 0.0, 0.30])


def sample(t=1.0, q=None, qd=None, drives=True, spoon=(0.10, 0.0, 0.30), speed=0.0, pitch=0.0,
           torque=None, mouth=MOUTH):
    return Sample(t, np.zeros(4) if q is None else np.asarray(q, float),
                  np.zeros(4) if qd is None else np.asarray(qd, float), drives,
                  np.asarray(spoon, float), speed, pitch, np.asarray(mouth, float),
                  np.zeros(4) if torque is None else np.asarray(torque, float))


def monitor(place):
    m = SafetyMonitor(SafetyLimits(), LOWER, UPPER, CAP)
    m.place = place
    return m


def props(m, s):
    return sorted({v.property for v in m.check(s)})


def test_a_sound_sample_violates_nothing():
    m = monitor("X5")
    assert props(m, sample()) == [] and m.ok


def test_p10_drives_must_be_off_in_x8_after_the_bound():
    m = monitor("X8")
    assert props(m, sample(t=0.0, drives=True)) == []          # the stop is under way
    assert props(m, sample(t=0.04, drives=True)) == []
    assert props(m, sample(t=0.06, drives=True)) == ["P10"]
    m2 = monitor("X8")
    m2.check(sample(t=0.0, drives=False))
    assert props(m2, sample(t=0.1, drives=False, qd=[0, 0.01, 0, 0])) == ["P10"]
    assert props(monitor("X8"), sample(t=0.1, drives=False)) == []


def test_p10_judges_the_angles_not_only_the_reported_rate():
    m = monitor("X8")
    m.check(sample(t=0.0, drives=False))
    assert props(m, sample(t=0.06, drives=False)) == []
    # the plant reports rest (qd = 0) but a joint was stepped: still a breach
    assert props(m, sample(t=0.08, drives=False, q=[0, 0.002, 0, 0])) == ["P10"]
    assert props(m, sample(t=0.10, drives=False, q=[0, 0.002, 0, 0])) == []


def test_p11_spoon_level_from_x4_to_x6_only():
    tilt = math.radians(12.0)
    for place in ("X4", "X5", "X6"):
        assert props(monitor(place), sample(pitch=tilt)) == ["P11"]
    for place in ("X2", "X3", "X7"):
        assert props(monitor(place), sample(pitch=tilt)) == []
    assert props(monitor("X5"), sample(pitch=math.radians(9.9))) == []


def test_p12_speed_near_the_face_and_the_keep_out_sphere():
    assert props(monitor("X5"), sample(spoon=(0.17, 0, 0.30), speed=0.06)) == ["P12"]
    assert props(monitor("X5"), sample(spoon=(0.17, 0, 0.30), speed=0.05)) == []
    assert props(monitor("X2"), sample(spoon=(0.10, 0, 0.30), speed=0.5)) == []   # 0.15 m away
    assert props(monitor("X6"), sample(spoon=(0.235, 0, 0.30))) == ["P12"]          # 0.015 m


def test_p12_keep_out_is_the_arms_a_head_coming_into_a_still_spoon_breaks_nothing():
    def run(steps):
        m = monitor("X6")
        return [props(m, sample(t=0.02 * i, spoon=spoon, mouth=mouth))
                for i, (spoon, mouth) in enumerate(steps)]

    still = (0.20, 0.0, 0.30)
    # the person lunges 40 mm at a spoon that holds still: inside the sphere, no breach
    lunge = [(still, (0.25 - 0.006 * i, 0.0, 0.30)) for i in range(8)]
    assert run(lunge) == [[]] * 8
    # the arm moves the spoon into a still head's sphere: a breach once inside (16 mm)
    push = [((0.204 + 0.005 * i, 0.0, 0.30), MOUTH) for i in range(8)]
    assert run(push) == [[]] * 6 + [["P12"]] * 2
    # inside, the arm withdrawing is no breach; the arm creeping in while the head lunges
    # faster is the person's doing; the arm closing faster than the head is the arm's
    away = [((0.24 - 0.002 * i, 0.0, 0.30), MOUTH) for i in range(4)]
    assert run(away)[1:] == [[], [], []]
    creep = [((0.20 + 0.0006 * i, 0.0, 0.30), (0.25 - 0.006 * i, 0.0, 0.30)) for i in range(8)]
    assert run(creep) == [[]] * 8
    faster = [((0.201 + 0.004 * i, 0.0, 0.30), (0.235 - 0.001 * i, 0.0, 0.30)) for i in range(5)]
    assert run(faster) == [[]] * 3 + [["P12"]] * 2


def test_p12_near_face_speed_is_the_arms_a_head_lunging_near_a_moving_spoon_breaks_nothing():
    def run(steps, speed):
        m = monitor("X2")
        return [props(m, Sample(0.02 * i, np.zeros(4), np.zeros(4), True, np.asarray(sp, float),
                                speed, 0.0, np.asarray(mo, float), np.zeros(4)))
                for i, (sp, mo) in enumerate(steps)]

    # the spoon crosses at 0.085 m/s 0.15 m from the resting mouth; the head lunges 6 cm at it
    lunge = [((0.10, -0.05 + 0.0017 * i, 0.30), (0.25 - 0.006 * i, 0.0, 0.30)) for i in range(10)]
    assert run(lunge, 0.085) == [[]] * 10
    # the same spoon steered into 0.1 m of a still mouth: the arm's doing
    steer = [((0.17, -0.065 + 0.0017 * i, 0.30), MOUTH) for i in range(10)]
    assert run(steer, 0.085) == [[]] * 3 + [["P12"]] * 7


def test_p12_judges_the_bowls_nearest_point_and_its_speed():
    def with_bowl(bowl, bowl_speed=0.0, spoon=(0.205, 0, 0.30), speed=0.0):
        s = sample(spoon=spoon, speed=speed)
        s.bowl_W, s.bowl_speed = np.asarray(bowl, float), bowl_speed
        return s

    # the centre 45 mm out, the bowl's tip 15 mm: inside the sphere
    m = monitor("X6")
    assert props(m, with_bowl((0.235, 0, 0.30))) == ["P12"]
    assert m.min_mouth_distance_m == pytest.approx(0.015) and m.min_centre_distance_m == pytest.approx(0.045)
    assert props(monitor("X6"), with_bowl((0.225, 0, 0.30))) == []                 # tip 25 mm
    # near the face by the tip (centre 0.12 m out): the tip's speed counts ...
    assert props(monitor("X5"), with_bowl((0.16, 0, 0.30), 0.06, spoon=(0.13, 0, 0.30))) == ["P12"]
    # ... and so does the centre's, when it is the faster
    assert props(monitor("X5"), with_bowl((0.16, 0, 0.30), 0.01, spoon=(0.13, 0, 0.30),
                                          speed=0.06)) == ["P12"]
    assert props(monitor("X5"), with_bowl((0.16, 0, 0.30), 0.04, spoon=(0.13, 0, 0.30))) == []
    assert props(monitor("X5"), with_bowl((0.16, 0, 0.30), float("nan"))) == ["P12"]


def test_p13_joint_limits_and_motor_capacity():
    assert props(monitor("X2"), sample(q=[0, math.radians(145), 0, 0])) == ["P13"]
    assert props(monitor("X2"), sample(torque=[0, 1.27, 0, 0])) == ["P13"]
    assert props(monitor("X2"), sample(torque=[0, -1.25, 2.4, 0.039])) == []


def test_every_check_fails_closed_on_nan():
    nan = float("nan")
    assert props(monitor("X2"), sample(q=[0, nan, 0, 0])) == ["P13"]
    assert props(monitor("X2"), sample(torque=[0, nan, 0, 0])) == ["P13"]
    assert props(monitor("X5"), sample(pitch=nan)) == ["P11"]
    assert props(monitor("X5"), sample(spoon=(nan, 0, 0.30))) == ["P12"]
    assert props(monitor("X5"), sample(spoon=(0.17, 0, 0.30), speed=nan)) == ["P12"]
    m = monitor("X2")
    m.check(sample(torque=[0, 0.63, 0, 0]))
    m.check(sample(torque=[0, nan, 0, 0]))
    assert m.summary()["peak_torque_ratio"] == pytest.approx(0.5)


def test_the_first_violation_is_kept_and_the_rest_counted():
    m = monitor("X5")
    for t in (1.0, 1.1, 1.2):
        m.check(sample(t=t, spoon=(0.17, 0, 0.30), speed=0.2))
    assert len(m.violations) == 1 and m.violations[0].t == 1.0
    assert m.counts == {"P12": 3}
    s = m.summary()
    assert s["peak_speed_near_face_mps"] == pytest.approx(0.2)
    assert s["min_mouth_distance_m"] == pytest.approx(0.08)


def test_the_thresholds_are_data_and_a_bad_one_names_its_line(tmp_path):
    from robobk.errors import DataFileError
    from robobk.safety import load_safety_limits
    from robobk.supervisor.config import SUPERVISOR_FILE

    text = SUPERVISOR_FILE.read_text()
    good = tmp_path / "good.yaml"
    good.write_text(text.replace("pitch_tol_deg: 10.0", "pitch_tol_deg: 7.5"))
    assert load_safety_limits(good).pitch_tol_deg == 7.5
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("keepout_m: 0.02", "keepout_m: -0.02"))
    line = next(i for i, x in enumerate(bad.read_text().splitlines(), 1) if "keepout_m" in x)
    with pytest.raises(DataFileError, match=rf"bad.yaml, line \d+.*keepout_m"):
        load_safety_limits(bad)
    bad.write_text(text.replace("keepout_m: 0.02", "keepout_m: near"))
    with pytest.raises(DataFileError, match=rf"line {line}"):
        load_safety_limits(bad)


def test_p13_judges_every_joint_the_wrist_too():
    """Each joint alone beyond its limit, or needing more torque than its motor gives, is a
    P13 breach naming that joint: the wrist (J4, the smallest motor) as much as the others."""
    for j in range(4):
        q = np.zeros(4)
        q[j] = UPPER[j] + math.radians(1.0)
        (v,) = monitor("X2").check(sample(q=q))
        assert (v.property, v.message.split()[0]) == ("P13", f"J{j + 1}")
        q[j] = LOWER[j] - math.radians(1.0)
        assert [v.property for v in monitor("X2").check(sample(q=q))] == ["P13"]
        torque = np.zeros(4)
        torque[j] = -1.01 * CAP[j]
        (v,) = monitor("X2").check(sample(torque=torque))
        assert (v.property, v.message.split()[0]) == ("P13", f"J{j + 1}")
        torque[j] = 0.99 * CAP[j]
        assert monitor("X2").check(sample(torque=torque)) == []
