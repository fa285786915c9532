"""The docs' calibration board on the simulated table (robobk/sim/board.py): what
``robobk calibrate capture --port sim`` photographs.  The twin's rendered views of it, at
the capture's planned poses around ``look_at_bowl``, give back the camera file's intrinsics
(``calibrate intrinsics``) and its mount (``calibrate handeye``): the sim's board is where
the twin's camera looks, and drawn from the pose Drake rendered."""

from __future__ import annotations

import math

import cv2
import numpy as np

from robobk.config.poses import load_poses
from robobk.config.scenario import default_scenario
from robobk.kinematics import default_arm
from robobk.plants.drake import DrakePlant, DrakePlantOptions
from robobk.sim.board import BOARD, SQUARE, BoardOnTable
from robobk.vision.calibration import calibrate_handeye, calibrate_intrinsics, find_corners
from robobk.vision.camera import load_camera
from robobk.vision.capture import plan_views


def _views():
    sc = default_scenario()
    poses = plan_views(load_poses(scenario=sc)["look_at_bowl"], default_arm())
    twin = DrakePlant(sc, None, DrakePlantOptions(camera=True), q0=poses[0])
    grab = BoardOnTable(twin)
    images = []
    for q in poses:
        twin.q = np.array(q)
        twin.advance(0.2)                 # a frame is due: the camera renders this pose
        images.append(cv2.cvtColor(grab().image, cv2.COLOR_RGB2GRAY))
    return poses, images


def test_the_simulated_board_gives_back_the_camera_file():
    poses, images = _views()
    assert all(find_corners(g, BOARD) is not None for g in images)   # every view sees it whole
    cam = load_camera(None)
    intr = calibrate_intrinsics(images, BOARD, SQUARE, base=cam)
    assert abs(intr.camera.fx / cam.fx - 1) < 0.01 and abs(intr.camera.cy - cam.cy) < 3
    res = calibrate_handeye(list(poses), images, cam.with_mount(np.eye(4)), BOARD, SQUARE)
    E = np.linalg.inv(cam.X_3C) @ res.X_3C
    assert np.linalg.norm(E[:3, 3]) < 0.002
    assert math.degrees(math.acos(min(1.0, (np.trace(E[:3, :3]) - 1) / 2))) < 1.0
