"""Calibration round trips: boards rendered at known poses with known intrinsics and mount."""

from __future__ import annotations

import json
import math

import cv2
import numpy as np
import pytest

from robobk.cli import main
from robobk.vision.calibration import (CalibrationError, calibrate_handeye, find_corners, parse_board,
                                       render_board)
from robobk.errors import DataFileError
from robobk.vision.camera import camera_pose, load_camera, save_camera

BOARD, SQUARE = (9, 6), 0.025


def _rot(v):
    return cv2.Rodrigues(np.asarray(v, float))[0]


@pytest.fixture(scope="module")
def true_camera():
    # intrinsics and a mount that differ from models/camera.yaml, so nothing is read back by accident
    cam = load_camera().with_intrinsics(331.0, 327.5, 322.5, 236.0)
    X = cam.X_3C.copy()
    X[:3, :3] = X[:3, :3] @ _rot([0.02, -0.015, 0.01])
    X[:3, 3] += (0.003, -0.002, 0.004)
    return cam.with_mount(X)


def test_intrinsics_round_trip_through_the_command(tmp_path, true_camera, capsys):
    rng = np.random.default_rng(3)
    paths = []
    for i in range(10):
        X = np.eye(4)
        X[:3, :3] = _rot(rng.uniform(-0.45, 0.45, 3))
        X[:3, 3] = (-0.1 + rng.uniform(-0.03, 0.03), -0.06 + rng.uniform(-0.03, 0.03), rng.uniform(0.3, 0.45))
        p = tmp_path / f"view{i:02d}.png"
        cv2.imwrite(str(p), render_board(true_camera, X, BOARD, SQUARE))
        paths.append(str(p))
    blank = tmp_path / "blank.png"
    cv2.imwrite(str(blank), np.full((480, 640), 128, np.uint8))
    out = tmp_path / "camera.yaml"
    code = main(["calibrate", "intrinsics", *paths, str(blank), "--board", "9x6", "--square",
                 str(SQUARE), "--out", str(out), "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) >= {"fx", "fy", "cx", "cy", "dist", "rms_px", "images_used"}
    assert len(d["images_used"]) == 10 and d["rejected"] == [str(blank)]
    for k in ("fx", "fy", "cx", "cy"):
        assert d[k] == pytest.approx(getattr(true_camera, k), rel=0.01), k
    cam = load_camera(out)                      # the written file reads back the same
    assert cam.fx == pytest.approx(d["fx"], abs=1e-3) and cam.width == 640


def _handeye_views(tmp_path, true_camera, poses, board_moves=None):
    """Write views of a board fixed on the table, seen from ``poses`` (joint vectors), and the
    intrinsics file; returns the command's arguments (without --out)."""
    import yaml

    base = np.radians([-10.0, 60.0, -100.0, 0.0])
    X_CB0 = np.eye(4)
    X_CB0[:3, 3] = (-0.1, -0.0625, 0.3)
    X_WB = camera_pose(base, true_camera) @ X_CB0          # the board, fixed on the table
    views = []
    for k, q in enumerate(poses):
        X = X_WB.copy()
        if board_moves is not None:
            X[:3, 3] += board_moves(k)
        img = render_board(true_camera, np.linalg.inv(camera_pose(q, true_camera)) @ X, BOARD, SQUARE)
        if find_corners(img, BOARD) is None:
            continue
        name = f"he{len(views):02d}.png"
        cv2.imwrite(str(tmp_path / name), img)
        views.append({"image": name, "joints_deg": [round(math.degrees(a), 6) for a in q]})
    (tmp_path / "views.yaml").write_text(yaml.safe_dump(views))
    intr = tmp_path / "intrinsics.yaml"
    save_camera(true_camera.with_mount(np.eye(4)), intr)
    return ["calibrate", "handeye", "--views", str(tmp_path / "views.yaml"), "--camera-file",
            str(intr), "--board", "9x6", "--square", str(SQUARE)]


def _random_poses(seed, n=14):
    rng = np.random.default_rng(seed)
    base = np.radians([-10.0, 60.0, -100.0, 0.0])
    return [base + rng.uniform(-0.25, 0.25, 4) for _ in range(n)]


def test_handeye_recovers_the_mount(tmp_path, true_camera, capsys):
    argv = _handeye_views(tmp_path, true_camera, _random_poses(5))
    out = tmp_path / "camera.yaml"
    code = main([*argv, "--out", str(out), "--json"])
    assert code == 0, capsys.readouterr().err
    d = json.loads(capsys.readouterr().out)
    assert d["views_used"] >= 10
    got = load_camera(out).X_3C
    E = np.linalg.inv(true_camera.X_3C) @ got
    assert np.linalg.norm(E[:3, 3]) < 0.002
    assert math.degrees(math.acos(min(1.0, (np.trace(E[:3, :3]) - 1) / 2))) < 1.0


def _one_axis_poses():
    base = np.radians([-10.0, 60.0, -100.0, 0.0])
    return [base + np.radians([d, 0, 0, 3 * k]) for k, d in enumerate((0, 5, 10, 15, 20))]


HANDEYE_REFUSALS = {
    # OpenCV prints "Hand-eye calibration failed!" and returns the zero mount for these
    "the same pose every time": (lambda: [np.radians([-10.0, 60.0, -100.0, 0.0])] * 5, None, [],
                                 ["turned by at most 0.0°"]),
    "only joint 1 turns": (_one_axis_poses, None, [], ["about one axis only"]),
    # a board that slides 2 mm between views: a consistent-looking mount, a large spread
    "the board moved": (lambda: _random_poses(5), lambda k: (0.002 * k, 0.0, 0.0), [],
                        ["the board's pose spreads by", "expected at most 5 mm"]),
    "a tight spread limit": (lambda: _random_poses(5), None, ["--max-spread-mm", "0.1",
                                                              "--max-spread-deg", "0.05"],
                             ["expected at most 0.1 mm / 0.05°"]),
}


@pytest.mark.parametrize("case", sorted(HANDEYE_REFUSALS))
def test_handeye_refuses_a_failed_or_ill_conditioned_solution(tmp_path, true_camera, capsys, case):
    poses, moves, extra, fragments = HANDEYE_REFUSALS[case]
    argv = _handeye_views(tmp_path, true_camera, poses(), moves)
    out = tmp_path / "camera.yaml"
    code = main([*argv, "--out", str(out), *extra])
    err = capsys.readouterr().err
    assert code == 1, err                           # a calibration that failed, as the issue asks
    assert "hand–eye calibration refused" in err and "Traceback" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert not out.exists()                         # nothing written


def test_handeye_spread_limits_are_range_checked(tmp_path, capsys):
    for opt, val in (("--max-spread-mm", "nan"), ("--max-spread-mm", "0"), ("--max-spread-deg", "90")):
        code = main(["calibrate", "handeye", "--views", "v.yaml", "--board", "9x6", "--square",
                     "0.02", "--out", str(tmp_path / "o.yaml"), opt, val])
        assert code == 2
        assert opt in capsys.readouterr().err
    assert not (tmp_path / "o.yaml").exists()


def test_bad_calibration_input_is_one_message(tmp_path, capsys):
    assert main(["calibrate", "intrinsics", str(tmp_path / "none.png"), "--board", "9x6", "--square",
                 "0.02", "--out", str(tmp_path / "o.yaml")]) == 2
    assert "no such image" in capsys.readouterr().err
    with pytest.raises(CalibrationError, match="COLSxROWS"):
        parse_board("9by6")
    with pytest.raises(CalibrationError, match="at least 3"):
        calibrate_handeye([np.zeros(4)], [np.zeros((480, 640), np.uint8)], load_camera(), BOARD, SQUARE)
    bad = tmp_path / "bad.yaml"
    bad.write_text("image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [1, 2]}\n")
    with pytest.raises(DataFileError, match="camera_matrix"):
        load_camera(bad)
    assert not (tmp_path / "o.yaml").exists()


def test_the_camera_file_mount_is_the_urdf_camera():
    """models/camera.yaml's mount is where the Drake scene puts Camera_Link's optical frame."""
    from robobk.plants.drake import DrakePlant

    cam = load_camera()
    plant = DrakePlant(options=None)
    for q in (np.zeros(4), np.array([0.4, 1.3, -0.7, 0.2])):
        plant.reset(q0=q)
        X_WC = plant.plant.EvalBodyPoseInWorld(plant.plant_context, plant.cam_body).multiply(plant.X_BC)
        assert np.allclose(camera_pose(q, cam), X_WC.GetAsMatrix4(), atol=1e-4)


def test_a_degenerate_solution_is_named():
    """What OpenCV may hand back when it fails (its zero mount, NaN, a non-rotation, a mount
    off the forearm) is refused with the reason, whatever the board's spread."""
    from robobk.vision.calibration import _solution_problem

    good = np.eye(4)
    good[:3, :3] = _rot([0.1, -0.2, 0.3])
    good[:3, 3] = (-0.004, 0.05, 0.02)
    assert _solution_problem(good, 0.5, 0.1, 5.0, 2.0) is None
    nan = good.copy()
    nan[0, 3] = np.nan
    skew = good.copy()
    skew[:3, :3] *= 1.1
    far = good.copy()
    far[:3, 3] = (0.5, 0.0, 0.0)
    for X, words in ((np.eye(4), "zero mount"), (nan, "non-finite"), (skew, "not a rotation"),
                     (far, "500 mm from the forearm")):
        why = _solution_problem(X, 0.0, 0.0, 5.0, 2.0)
        assert why is not None and words in why, (words, why)


def test_captured_views_recover_the_mount(tmp_path, true_camera):
    """``capture_views`` drives a plant through the planned poses and writes the views file;
    a board fixed on the table, seen by a camera of known mount, gives that mount back
    within 2 mm and 1° (the views file and images read as ``calibrate handeye`` reads them)."""
    import yaml

    from robobk.kinematics import default_arm
    from robobk.plants import CameraFrame
    from robobk.plants.ideal import IdealPlant
    from robobk.vision.capture import capture_views, plan_views

    arm = default_arm()
    centre = np.radians([-10.0, 60.0, -100.0, 0.0])
    X_CB0 = np.eye(4)
    X_CB0[:3, 3] = (-0.1, -0.0625, 0.3)
    X_WB = camera_pose(centre, true_camera) @ X_CB0          # the board, fixed on the table

    def frames(t, q):
        img = render_board(true_camera, np.linalg.inv(camera_pose(q, true_camera)) @ X_WB, BOARD, SQUARE)
        return CameraFrame(t, img)

    plant = IdealPlant(q0=centre, frame_source=frames)
    views = capture_views(plant, plant.camera_frame, plan_views(centre, arm), tmp_path, arm)
    assert len(views) == 12 and np.allclose(plant.joint_state().q, centre)   # back at the start
    assert yaml.safe_load((tmp_path / "views.yaml").read_text()) == views
    joints = [np.radians(v["joints_deg"]) for v in views]
    images = [cv2.imread(str(tmp_path / v["image"]), cv2.IMREAD_GRAYSCALE) for v in views]
    res = calibrate_handeye(joints, images, true_camera.with_mount(np.eye(4)), BOARD, SQUARE)
    E = np.linalg.inv(true_camera.X_3C) @ res.X_3C
    assert res.views_used >= 10
    assert np.linalg.norm(E[:3, 3]) < 0.002
    assert math.degrees(math.acos(min(1.0, (np.trace(E[:3, :3]) - 1) / 2))) < 1.0


def test_a_fault_during_capture_stops_it(tmp_path):
    from robobk.errors import PlantFault
    from robobk.kinematics import default_arm
    from robobk.plants.ideal import IdealPlant
    from robobk.vision.capture import capture_views, plan_views

    arm = default_arm()
    centre = np.radians([-10.0, 60.0, -100.0, 0.0])
    plant = IdealPlant(q0=centre)
    plant.inject("estop_pressed", source="pin")
    with pytest.raises(PlantFault, match="estop_pressed"):
        capture_views(plant, plant.camera_frame, plan_views(centre, arm), tmp_path, arm)
    assert plant.stops == 1 and not (tmp_path / "views.yaml").exists()
    with pytest.raises(CalibrationError, match="expected 3..40 views"):
        plan_views(centre, arm, n=2)


def test_capture_refuses_a_move_into_the_table():
    """The planned moves are checked against the model's scene before the port is opened."""
    from robobk.commands.calibrate import _check_clearance
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario
    from robobk.kinematics import default_arm

    arm, sc = default_arm(), default_scenario()
    poses = load_poses(scenario=sc)
    _check_clearance([poses["detect"]], poses["home"], arm, sc)          # the named poses: clear
    down = np.array(poses["home"], dtype=float)
    down[1] = np.radians(-60.0)                                          # the upper arm points down
    with pytest.raises(CalibrationError, match="clearance along the move"):
        _check_clearance([down], poses["home"], arm, sc)
