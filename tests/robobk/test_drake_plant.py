"""DrakePlant: steppers that follow or stall, limits, collisions, the camera, the protocol."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.motion import JointTrajectory, trapezoid
from robobk.sim.person import Behaviour, PersonScript, Trigger
from robobk.plants import Plant
from robobk.plants.drake import DrakePlant, DrakePlantOptions
from robobk.config.poses import load_poses


@pytest.fixture(scope="module")
def poses():
    return load_poses()


@pytest.fixture(scope="module")
def plant(poses):
    p = DrakePlant(options=DrakePlantOptions(camera=True), q0=poses["home"])
    yield p
    p.close()


@pytest.fixture
def fresh(plant, poses):
    plant.reset(poses["home"], PersonScript(), camera=False)
    return plant


def run_until_still(p, limit=30.0):
    evs = []
    t_end = p.now() + limit
    while p.now() < t_end:
        p.advance(0.1)
        evs += p.events()
        if not p.joint_state().moving:
            break
    return evs


def test_it_meets_the_plant_protocol(fresh):
    assert isinstance(fresh, Plant)
    js = fresh.joint_state()
    assert len(js.q) == 4 and js.drives_enabled and not js.moving


def test_a_move_follows_the_trapezoid_and_reports_its_end(fresh, poses):
    traj = trapezoid(poses["home"], poses["detect"], scale=0.5)
    mid = fresh.move(traj, tag="test")
    fresh.advance(traj.duration / 2)
    q_mid, _ = traj.sample(traj.times[0] + fresh.now())
    assert np.allclose(fresh.joint_state().q, q_mid, atol=1e-9)
    evs = run_until_still(fresh)
    done = [e for e in evs if e.name == "move_done"]
    assert [e.data["move_id"] for e in done] == [mid] and done[0].data["tag"] == "test"
    assert np.allclose(fresh.joint_state().q, poses["detect"], atol=1e-9)
    assert done[0].time == pytest.approx(traj.duration, abs=fresh.options.step_s + 1e-9)


def test_estop_halts_at_once_and_disables_the_drives(fresh, poses):
    fresh.move(trapezoid(poses["home"], poses["detect"], scale=0.5))
    fresh.advance(1.0)
    q = np.array(fresh.joint_state().q)
    fresh.estop()
    fresh.advance(1.0)
    evs = fresh.events()
    assert "move_stopped" in [e.name for e in evs]
    assert not fresh.drives_enabled
    assert np.array_equal(fresh.joint_state().q, q)
    mid = fresh.move(trapezoid(q, poses["home"]))
    fresh.advance(0.1)
    rej = [e for e in fresh.events() if e.name == "move_rejected"]
    assert rej and rej[0].data["move_id"] == mid
    assert np.array_equal(fresh.joint_state().q, q)


def test_stop_decelerates_to_rest_within_the_stepper_ramp(fresh, poses):
    traj = trapezoid(poses["home"], poses["detect"], scale=1.0)
    fresh.move(traj)
    fresh.advance(traj.duration / 2)
    qd = np.abs(fresh.joint_state().qd)
    q0 = np.array(fresh.joint_state().q)
    assert qd.max() > 0
    fresh.stop()
    evs = run_until_still(fresh)
    assert [e.name for e in evs if e.name.startswith("move_")] == ["move_stopped"]
    travelled = np.abs(np.array(fresh.joint_state().q) - q0)
    bound = qd ** 2 / (2 * fresh.arm.a_max) + qd * fresh.options.step_s + 1e-9
    assert np.all(travelled <= bound) and travelled.max() > 0
    assert fresh.drives_enabled


def test_a_push_beyond_the_motor_stalls_the_joint(fresh, poses):
    push = Behaviour("overload", Trigger(at_s=0.0), duration_s=None, joint="J2", torque_Nm=2.0)
    fresh.reset(poses["home"], PersonScript(behaviours=[push]))
    fresh.move(trapezoid(poses["home"], poses["detect"], scale=0.5))
    evs = run_until_still(fresh, 10.0)
    stall = [e for e in evs if e.name == "stall"]
    assert stall and stall[0].data["joint"] == "J2"
    assert stall[0].data["required_Nm"] > stall[0].data["capacity_Nm"]
    assert fresh.joint_state().q[1] == pytest.approx(poses["home"][1], abs=0.05)
    assert not np.allclose(fresh.joint_state().q, poses["detect"], atol=1e-3)


def test_a_push_within_the_motor_does_not_stall(fresh, poses):
    push = Behaviour("overload", Trigger(at_s=0.0), duration_s=None, joint="J2", torque_Nm=0.3)
    fresh.reset(poses["home"], PersonScript(behaviours=[push]))
    fresh.move(trapezoid(poses["home"], poses["detect"], scale=0.5))
    evs = run_until_still(fresh, 10.0)
    assert "stall" not in [e.name for e in evs]
    assert np.allclose(fresh.joint_state().q, poses["detect"], atol=1e-9)


def test_a_move_past_a_joint_limit_is_stopped_at_the_limit(fresh, poses):
    q0 = poses["home"]
    q1 = q0.copy()
    q1[2] = np.radians(-170.0)                 # J3 limit is -155 deg
    fresh.move(JointTrajectory(np.array([0.0, 4.0]), np.array([q0, q1])))
    evs = run_until_still(fresh, 10.0)
    lim = [e for e in evs if e.name == "limit"]
    assert lim and lim[0].data["joint"] == "J3"
    assert fresh.joint_state().q[2] >= fresh.arm.lower[2] - 1e-12
    # P13 judges the commanded angle: the stop at the limit must not hide the breach
    assert fresh.monitor.counts.get("P13", 0) >= 1
    assert any(v.property == "P13" and "J3" in v.message for v in fresh.monitor.violations)
    assert any(e.name == "safety_violation" and e.data["property"] == "P13" for e in evs)


def test_driving_the_spoon_into_the_table_is_a_collision(fresh, poses):
    q0 = poses["ready_to_pick"]
    fresh.reset(q0)
    q1 = q0.copy()
    q1[1] -= np.radians(40.0)                  # shoulder down: the spoon goes through the table
    fresh.move(trapezoid(q0, q1, scale=0.3))
    evs = run_until_still(fresh, 20.0)
    hits = [e for e in evs if e.name == "collision"]
    assert hits and any("table::top" in pair or "bowl::" in " ".join(pair)
                        for pair in map(tuple, hits[0].data["pairs"]))
    assert not fresh.joint_state().moving


def test_the_named_poses_are_collision_free(fresh, poses):
    for name in ("home", "detect", "ready_to_pick", "pick_1", "pick_2", "pick_3"):
        fresh.reset(poses[name])
        fresh.advance(0.05)
        assert "collision" not in [e.name for e in fresh.events()], name


def test_the_camera_renders_640x480_and_sees_the_mouth_from_detect(plant, poses):
    plant.reset(poses["detect"], PersonScript(), camera=True)
    plant.advance(0.2)
    f = plant.camera_frame()
    assert f.image.shape == (480, 640, 3) and f.image.dtype == np.uint8
    assert f.image.std() > 5                  # not a blank frame
    assert f.truth["mouth_visible"] and 0 <= f.truth["mouth_px"][0] < 640
    plant.set_camera(False)
    plant.advance(0.2)
    assert plant.camera_frame().image is None and plant.camera_frame().truth["mouth_visible"]


def test_the_face_is_not_visible_from_the_bowl_or_when_turned_away(fresh, poses):
    fresh.reset(poses["ready_to_pick"])
    assert not fresh.camera_frame().truth["mouth_visible"]
    away = Behaviour("turn_away", Trigger(at_s=0.0), duration_s=None)
    fresh.reset(poses["detect"], PersonScript(behaviours=[away]))
    fresh.advance(0.3)
    assert not fresh.camera_frame().truth["mouth_visible"]


def test_the_food_on_the_spoon_adds_its_weight_to_the_shoulder_torque(fresh, poses):
    fresh.reset(poses["ready_to_pick"])
    fresh.advance(0.04)
    empty = fresh.torque.copy()
    fresh.spoon_loaded = True
    fresh.advance(0.04)
    loaded = fresh.torque.copy()
    r = float(np.hypot(*fresh.spoon_W[:2]))          # lever of the food about the shoulder axis
    expected = fresh.options.food_mass_kg * fresh.arm.gravity * r
    assert abs(loaded[1] - empty[1]) == pytest.approx(expected, rel=0.05)
    assert abs(loaded[0] - empty[0]) < 1e-9            # a vertical load does not turn the column


# -- the spoon's load cell (robobk.plants.loadcell) ------------------------------------------
def test_the_load_cell_reads_the_food_on_the_spoon_at_the_chips_rate(fresh, poses):
    fresh.reset(poses["ready_to_pick"])
    fresh.advance(0.04)
    empty = fresh.load_reading()
    assert empty.healthy and abs(empty.grams) < 1e-6
    fresh.spoon_loaded = True
    fresh.advance(0.1)
    full = fresh.load_reading()
    assert full.grams == pytest.approx(fresh.options.food_mass_kg * 1000, rel=1e-6)
    assert full.seq - empty.seq == pytest.approx(0.1 * 80, abs=1)   # a sample per 12.5 ms


def _spoon_at_the_mouth(plant, poses):
    from robobk.kinematics import inverse

    q = inverse(plant.mouth_W, 0.0, plant.scenario.feeding.elbow, plant.arm)
    plant.reset(poses["home"])
    plant.q = np.array(q, dtype=float)


def test_a_spoon_pressed_into_the_head_is_a_contact_the_plant_halts_on(fresh, poses):
    _spoon_at_the_mouth(fresh, poses)
    fresh.advance(0.02)
    faults = [e.data for e in fresh.events() if e.name == "fault"]
    assert [f["code"] for f in faults] == ["CONTACT"], faults
    assert faults[0]["force_n"] < -fresh._limits.contact_limit_n     # pushes the spoon up
    assert fresh.contact_n > 0 and not fresh.drives_enabled


def test_the_twin_of_the_firmware_leaves_the_contact_halt_to_the_firmware(fresh, poses):
    _spoon_at_the_mouth(fresh, poses)
    fresh.cell_halts = False
    try:
        fresh.advance(0.02)
        assert not [e for e in fresh.events() if e.name == "fault"]
        assert fresh.drives_enabled and fresh.load_reading().newtons < -4.0   # it still reads it
    finally:
        fresh.cell_halts = True


def test_a_dead_cell_is_a_fault_not_a_zero(fresh, poses):
    fresh.reset(poses["ready_to_pick"])
    fresh.cell.dead = True
    fresh.advance(0.05)
    assert [e.data["code"] for e in fresh.events() if e.name == "fault"] == ["LOADCELL"]
    assert not fresh.load_reading().healthy


class _Sup:
    """The supervisor as an action sees it (the component under test is the action)."""

    def __init__(self, plant):
        self.plant, self.posted = plant, []

    def now(self):
        return self.plant.now()

    def post(self, signal, source=None, data=None):
        self.posted.append((signal, dict(data or {})))


def _action(plant, poses, cls, place):
    """``cls`` (a feeding action) started in ``place`` on ``plant``: (supervisor, ctx, action, meal)."""
    from robobk.feeding.actions import Meal, load_feeding_params
    from robobk.sim.perception import SimulatedPerception
    from robobk.supervisor.core import ActionContext

    # the load cell is under test: the simulated sensor, chosen, answers the camera's questions
    meal = Meal(bites=1, poses=poses, scenario=plant.scenario, params=load_feeding_params(),
                arm=plant.arm, perception=SimulatedPerception())
    sup = _Sup(plant)
    ctx = ActionContext(sup, place, cls.__name__)
    act = cls(meal)
    act.start(ctx)
    return sup, ctx, act, meal


def _scoop(plant, poses, food_kg, empty_scoops=0):
    from dataclasses import replace

    from robobk.feeding.actions import Scoop

    keep = plant.options
    plant.options = replace(keep, food_mass_kg=food_kg)
    try:
        plant.reset(poses["pick_1"])
        plant.empty_scoops = empty_scoops          # the campaign's spoon_empty
        plant.advance(0.02)
        sup, ctx, act, meal = _action(plant, poses, Scoop, "X3")
        while not sup.posted and plant.now() < 30.0:
            plant.advance(0.02)
            for ev in plant.events():
                act.on_plant_event(ctx, ev)
            act.tick(ctx)
        return sup.posted, meal
    finally:
        plant.options = keep


def test_the_scoop_is_weighed_and_a_light_one_is_scooped_again_then_the_person_asked(fresh, poses):
    posted, meal = _scoop(fresh, poses, 0.010)
    assert posted == [("u3", {"load_g": 10.0, "by": "load"})]
    posted, meal = _scoop(fresh, poses, 0.002)         # 2 g: under feeding.load.portion_min_g
    assert posted == [("u10", {"reason": "nothing on the spoon", "load_g": 2.0, "by": "load"})]
    assert meal.scoops == meal.params.scoop_retries    # scooped again each time it could


def test_the_bite_is_the_load_falling_at_the_mouth_not_the_persons_event(fresh, poses):
    from robobk.feeding.actions import HoldForBite
    from robobk.plants.base import PlantEvent

    fresh.reset(poses["ready_to_pick"])
    fresh.spoon_loaded = True
    sup, ctx, act, meal = _action(fresh, poses, HoldForBite, "X6")
    for _ in range(10):
        fresh.advance(0.02)
        act.tick(ctx)
    act.on_plant_event(ctx, PlantEvent("bite_taken", fresh.now()))   # truth: scoring only
    assert sup.posted == [] and meal.bites_delivered == 0
    fresh.spoon_loaded = False                      # the food leaves the spoon
    for _ in range(10):
        fresh.advance(0.02)
        act.tick(ctx)
    assert sup.posted == [("u6", {"bite": 1, "by": "load", "load_g": 0.0, "held_g": 10.0})]


def test_a_spoon_that_arrives_empty_is_retracted_at_once_and_no_bite_counted(fresh, poses):
    from robobk.feeding.actions import HoldForBite

    fresh.reset(poses["ready_to_pick"])
    fresh.spoon_loaded = False                      # the food fell off on the way
    sup, ctx, act, meal = _action(fresh, poses, HoldForBite, "X6")
    for _ in range(10):
        fresh.advance(0.02)
        act.tick(ctx)
    assert sup.posted == [("u6", {"by": "load", "empty": True, "load_g": 0.0})]
    assert meal.bites_delivered == 0


def test_a_scoop_that_picks_up_nothing_is_made_again(fresh, poses):
    posted, meal = _scoop(fresh, poses, 0.010, empty_scoops=1)
    assert posted == [("u3", {"load_g": 10.0, "by": "load"})]
    assert meal.scoops == 2                            # the empty one, then the loaded one
