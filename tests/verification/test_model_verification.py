"""Model verification: end to end, and each kind of check failing when it should."""

import json
import shutil

import numpy as np
import pytest

from robobk.kinematics import default_arm, sample_joints, spoon_position
from robobk.config.scenario import MODELS_DIR, default_scenario, load_scenario
from verification.model import run_model_verification
from verification.model.checks_collision import check_collisions
from verification.model.checks_kinematics import drake_tool_positions, wrist_margin
from verification.model.checks_loads import drake_torques, seed_static
from verification.model.checks_urdf import check_urdf
from verification.model.check import seed_reference
from verification.model.scene import ModelScene
from verification.model.trajectories import feeding_approach, named_pose_tour

ARM = default_arm()
SC = default_scenario()


@pytest.fixture(scope="module")
def scene():
    return ModelScene(SC, ARM)


def test_end_to_end_report_and_json(tmp_path, capsys):
    code = run_model_verification(tmp_path, as_json=True)
    out = json.loads(capsys.readouterr().out)
    ids = {c["id"] for c in out["checks"]}
    assert code == 0, [c for c in out["checks"] if not c["passed"]]
    for c in out["checks"]:
        assert set(c) == {"id", "text", "passed", "value", "limit"}
    assert {"urdf.inertia_valid", "fk.drake_agreement", "load.seed_static",
            "load.drake_margins", "collision.tour", "collision.feeding",
            "feeding.mouth_distance", "workspace.coverage"} <= ids
    html = (tmp_path / "model-report.html").read_text()
    assert html.count("data:image/png;base64,") >= 5
    full = json.loads((tmp_path / "model-report.json").read_text())
    fk = full["details"]["fk.drake_agreement"]
    assert 1.6 < fk["max_mm"] < 1.8  # the URDF tool's lateral offset
    # docs/model-verification.md quotes the report's figures ("Measured")
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "model-verification.md").read_text()
    doc = " ".join(doc.split())
    text = {c["id"]: c["text"] for c in out["checks"]}
    m = re.search(r"is ([\d.]+) mm from the mouth point .* spoon is ([\d.]+) mm clear", text["feeding.mouth_distance"])
    assert f"{m[1]} mm from the mouth point, {m[2]} mm clear of the face" in doc, m[0]
    m = re.search(r"annulus ([\d.]+) mm", text["workspace.coverage"])
    assert f"is {m[1]} mm inside the reach" in doc, m[0]
    m = re.search(r"smallest margin ([\d.]+) N·m of ([\d.]+) \((J\d)", text["load.drake_margins"])
    assert f"smallest {float(m[1]):.2f} N·m of {float(m[2]):.2f} ({m[3]})" in doc, m[0]
    m = re.search(r"smallest clearance ([\d.]+) mm", text["collision.poses"])
    assert f"smallest clearance {m[1]} mm" in doc, m[0]


def test_failing_check_gives_exit_1(tmp_path, capsys):
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    f = models / "scenario.yaml"
    f.write_text(f.read_text().replace("fk_tolerance_mm: 2.5", "fk_tolerance_mm: 1.0")
                 .replace("fk_configurations: 10000", "fk_configurations: 300"))
    code = run_model_verification(tmp_path / "out", as_json=True,
                                  scenario=load_scenario(f), plots=False)
    out = json.loads(capsys.readouterr().out)
    failed = [c["id"] for c in out["checks"] if not c["passed"]]
    assert code == 1 and "fk.drake_agreement" in failed


def test_drake_fk_agrees_with_dh_up_to_the_tool_offset():
    q = sample_joints(300, 9)
    P, _ = drake_tool_positions(q, ARM, SC)
    dev = np.linalg.norm(P - spoon_position(q), axis=1)
    assert np.allclose(dev, np.hypot(1.6819e-3, 0.02e-3), atol=1e-7)


def test_collision_is_detected_in_the_table(scene):
    q_down = np.radians([0.0, -60.0, 0.0, 0.0])  # the arm reaching into the table
    d, a, b = scene.min_distance(q_down)
    assert d < 0 and "table" in a + b


def test_collision_check_fails_when_the_person_moves_into_the_arm(tmp_path):
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    f = models / "scene.dmd.yaml"
    # closer and higher: the arm's feeding poses run into the person; 0.21 m out (not nearer)
    # keeps the approach start (mouth + stand-off + approach) in front of the base's axis
    f.write_text(f.read_text().replace("translation: [0.33, 0.0, 0.32]",
                                       "translation: [0.21, 0.0, 0.40]"))
    sc = load_scenario(models / "scenario.yaml")
    from robobk.config.poses import pose_sequence

    names, poses = pose_sequence(scenario=sc)
    checks, _ = check_collisions(sc, ARM, poses, named_pose_tour(names, poses, ARM, sc)[:3],
                                 feeding_approach(poses, ARM, sc))
    by = {c.id: c for c in checks}
    assert not by["collision.feeding"].passed


def test_urdf_with_invalid_inertia_is_flagged(tmp_path):
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    u = models / "robobk.urdf"
    u.write_text(u.read_text().replace('izz="0.000111974819748886"', 'izz="0.002"'))
    sc = load_scenario(models / "scenario.yaml")
    by = {c.id: c for c in check_urdf(sc, ARM)}
    assert not by["urdf.inertia_valid"].passed
    assert not by["urdf.loads"].passed  # Drake warns (and would silently repair it)


def test_urdf_mass_changed_is_flagged(tmp_path):
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    u = models / "robobk.urdf"
    u.write_text(u.read_text().replace('<mass value="0.340007908318219"/>',
                                       '<mass value="0.35"/>'))
    sc = load_scenario(models / "scenario.yaml")
    by = {c.id: c for c in check_urdf(sc, ARM)}
    assert not by["urdf.matches_seed"].passed


def test_seed_static_figures():
    ref = seed_reference()["static_load"]
    T2, T3, T4 = seed_static(ref, 0.699)
    assert T2 == pytest.approx(1.0246, abs=5e-4)
    assert T3 == pytest.approx(0.247, abs=5e-4)
    # corrected joint-4 bound (the seed's 0.699 N does not follow from 0.04 N.m)
    W = (0.04 - ref["weights_N"]["W4"] * ref["lengths_m"]["L4"] / 2) / ref["lengths_m"]["L4"]
    assert W == pytest.approx(0.717, abs=1e-3)
    assert seed_static(ref, W)[2] == pytest.approx(0.04)


def test_drake_gravity_torque_matches_a_hand_check():
    # arm horizontal, at rest: J2 holds every link beyond it; compare with sum m g x_com
    from verification.model.scene import arm_only_plant

    plant, ctx = arm_only_plant(ARM, SC)
    z = np.zeros((1, 4))
    tau = drake_torques(z, z, z, ARM, SC)[0]
    assert abs(tau[0]) < 1e-9                      # vertical axis: no gravity torque
    plant.SetPositions(ctx, ARM.to_urdf(np.zeros(4)))
    shoulder = plant.GetFrameByName("Link_2").CalcPoseInWorld(ctx).translation()
    moment = 0.0
    for name in ("Link_2", "Link_3", "Link_4", "Link_tool", "Camera_Link"):
        body = plant.GetBodyByName(name)
        X = body.body_frame().CalcPoseInWorld(ctx)
        com = X.multiply(body.default_com())
        moment += body.default_mass() * 9.81 * (com[0] - shoulder[0])
    assert abs(tau[1]) == pytest.approx(moment, rel=1e-9)
    # a payload adds W x lever at the spoon
    tau_p = drake_torques(z, z, z, ARM, SC, payload_N=1.0)[0]
    P, _ = drake_tool_positions(z, ARM, SC)
    assert abs(tau_p[1] - tau[1]) == pytest.approx(P[0, 0] - shoulder[0], rel=1e-9)


def test_wrist_margin_sign():
    assert wrist_margin([[0.25, 0, 0.15]], 0.0, ARM)[0] > 0
    assert wrist_margin([[0.6, 0, 0.15]], 0.0, ARM)[0] < 0


def test_motion_radii_bound_the_arm():
    from verification.model.checks_collision import motion_radii

    R = motion_radii(ModelScene(SC, ARM))
    assert R[0] >= ARM.reach and R[1] >= ARM.reach      # whole arm beyond J1 and J2
    assert R[3] >= ARM.a[3] and np.all(np.diff(R) < 0)  # shrinking towards the spoon


def test_collision_between_samples_is_found(scene):
    """Both ends are clear; sweeping J1 at scooping height crosses the bowl's wall."""
    from robobk.motion import trapezoid
    from robobk.config.poses import load_poses
    from verification.model.checks_collision import certified_clearance, motion_radii

    q = load_poses()["pick_1"]
    qa, qb = q.copy(), q.copy()
    qa[0], qb[0] = np.radians(-100), np.radians(10)
    assert scene.min_distance(qa)[0] > 0.01 and scene.min_distance(qb)[0] > 0.01
    r = certified_clearance(scene, trapezoid(qa, qb), 2, 0.001, motion_radii(scene))
    assert not r["certified"] and r["min"][0] < 0 and "bowl" in r["min"][2]


def test_wrong_urdf_mapping_is_caught(tmp_path):
    from robobk.kinematics import load_arm
    from robobk.config.poses import load_poses
    from verification.model.checks_kinematics import check_kinematics

    text = open(ARM.file).read().replace(
        "urdf: {joint: Joint_4, sign: 1.0, offset_deg: 0.0}",
        "urdf: {joint: Joint_4, sign: -1.0, offset_deg: 0.0}")
    f = tmp_path / "arm.yaml"
    f.write_text(text)
    bad = load_arm(f)
    by = {c.id: c for c in check_kinematics(SC, bad, load_poses())}
    assert not by["fk.drake_agreement"].passed
    assert not by["fk.drake_orientation"].passed
