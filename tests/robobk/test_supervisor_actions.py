"""The feeding actions' planning: the near-face speed governor and the parameters file."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.errors import DataFileError
from robobk.kinematics import spoon_position
from robobk.motion import trapezoid
from robobk.config.poses import load_poses
from robobk.config.scenario import default_scenario, mouth_position
from robobk.feeding.actions import FeedingParams, Meal, load_feeding_params
from robobk.sim.perception import SimulatedPerception


@pytest.fixture(scope="module")
def meal():
    return Meal(bites=1, poses=load_poses(), scenario=default_scenario(), params=load_feeding_params(),
                perception=SimulatedPerception())


def spoon_speeds(traj, n=2000):
    t = np.linspace(traj.times[0], traj.times[-1], n)
    q, _ = traj.sample(t)
    p = spoon_position(q)
    v = np.linalg.norm(np.gradient(p, t, axis=0), axis=1)
    d = np.linalg.norm(p - mouth_position(), axis=1)
    return v, d


def test_the_governor_slows_the_spoon_only_near_the_face(meal):
    raw = trapezoid(meal.poses["ready_to_pick"], meal.poses["detect"], scale=0.5)
    v, d = spoon_speeds(raw)
    assert d.min() < 0.10 and v[d < 0.10].max() > 0.05        # the direct path is too fast there
    gov = meal.govern(raw)
    v2, d2 = spoon_speeds(gov)
    assert np.allclose(gov.q, raw.sample(np.linspace(raw.times[0], raw.times[-1], 400))[0])
    assert v2[d2 < 0.10].max() <= meal.params.near_face_speed_mps * 1.05
    assert raw.duration < gov.duration < raw.duration * 10
    assert np.allclose(gov.qd[[0, -1]], 0.0)


def test_the_straight_approach_and_retract_are_governed_too():
    # a scenario asking for a fast straight line to the mouth must still be slowed at the face
    from dataclasses import replace
    from types import SimpleNamespace

    from robobk.sim.perception import FaceDetection
    from robobk.plants.ideal import IdealPlant
    from robobk.feeding.actions import ApproachMouth, Retract

    sc = default_scenario()
    fast = replace(sc, feeding=replace(sc.feeding, linear_speed_mm_s=90.0, linear_accel_mm_s2=200.0))
    m = Meal(bites=1, poses=load_poses(), scenario=fast, params=load_feeding_params(),
             perception=SimulatedPerception())
    m.face = FaceDetection(320.0, 240.0, (0.0, 0.0), 0.2, tuple(mouth_position()))
    line = ApproachMouth(m).plan(None)[1]
    v, d = spoon_speeds(line)
    # the line reaches the stand-off, well inside the governed zone (d < 0.10 m)
    assert d.min() <= fast.feeding.stand_off_mm / 1000 + 0.002
    assert v[d < 0.10].max() <= m.params.near_face_speed_mps * 1.05
    ctx = SimpleNamespace(plant=IdealPlant(q0=line.end))
    back = Retract(m).plan(ctx)[0]
    v, d = spoon_speeds(back)
    assert v[d < 0.10].max() <= m.params.near_face_speed_mps * 1.05


def test_the_approach_is_slow_all_the_way_even_to_a_face_placed_wrong():
    # the camera placed the mouth 30 mm too deep (a false face, a wrong distance): both moves
    # of the approach stay under the near-face speed wherever they pass the real mouth
    from robobk.feeding.actions import ApproachMouth
    from robobk.sim.perception import FaceDetection

    sc = default_scenario()
    m = Meal(bites=1, poses=load_poses(), scenario=sc, params=load_feeding_params(),
             perception=SimulatedPerception())
    u = np.asarray(sc.feeding.approach_direction, float)
    wrong = mouth_position() - 0.03 * u / np.linalg.norm(u)
    m.face = FaceDetection(320.0, 240.0, (0.0, 0.0), 0.2, tuple(wrong))
    m.mouth = wrong
    start, line = ApproachMouth(m).plan(None)
    to_start = start(m.poses["detect"])
    cap = m.params.near_face_speed_mps * 1.05
    for traj in (to_start, line):             # everywhere, not only near the placed mouth
        v, d = spoon_speeds(traj)
        assert v.max() <= cap, (v.max(), d[v.argmax()])


def test_the_governor_leaves_moves_far_from_the_face_alone(meal):
    raw = trapezoid(meal.poses["home"], meal.poses["ready_to_pick"], scale=0.5)
    assert meal.govern(raw) is raw


def test_the_feeding_parameters_load_and_are_checked(tmp_path):
    assert load_feeding_params().centred_px == 20.0
    p = tmp_path / "s.yaml"
    p.write_text("feeding:\n  ibvs_period_s: 0\n")
    with pytest.raises(DataFileError, match=r"s.yaml, line 2 \(feeding.ibvs_period_s\): expected a number "
                                            r"more than 0, found integer 0"):
        load_feeding_params(p)
    with pytest.raises(ValueError):
        FeedingParams(picks=())


def test_the_governor_reaches_as_far_as_the_spoon_bowls_edge():
    # a straight line whose spoon centre stays between near_face + margin and that plus the
    # bowl's reach from the mouth: only the bowl's leading edge comes near the face
    from robobk.motion import cartesian_line
    from robobk.config.urdf import spoon_bowl_reach

    sc, params = default_scenario(), load_feeding_params()
    reach = spoon_bowl_reach(sc)
    assert reach == pytest.approx(0.5 * np.sqrt(0.025**2 + 0.006**2 + 0.040**2))   # the URDF box
    zone = params.near_face_m + params.near_face_margin_m
    m = mouth_position(sc)
    u = np.array([-1.0, 0.0, 0.0])
    a, b = m + u * (zone + 0.6 * reach) + [0, 0.06, 0], m + u * (zone + 0.6 * reach) - [0, 0.06, 0]
    line = cartesian_line(a, b, 0.0, "up", v_lin=0.2, a_lin=0.5)
    v, d = spoon_speeds(line)
    assert d.min() > zone and v.max() > 0.05
    bare = Meal(bites=1, poses=load_poses(), scenario=sc, params=params, spoon_reach_m=0.0,
                perception=SimulatedPerception())
    assert bare.govern(line).duration == line.duration                 # the centre alone: untouched
    full = Meal(bites=1, poses=load_poses(), scenario=sc, params=params,  # reach from the URDF
                perception=SimulatedPerception())
    assert full.spoon_reach_m == reach
    v2, _ = spoon_speeds(full.govern(line))
    assert v2.max() <= params.near_face_speed_mps * 1.05
