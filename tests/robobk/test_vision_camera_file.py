"""The camera file: the module it names, its ranges, and a lens distortion rendered by the
simulation exactly as the detectors undo it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robobk.errors import DataFileError
from robobk.vision.camera import CAMERA_FILE, load_camera, save_camera


def test_the_shipped_camera_sees_a_face_whole_from_0_1_m_and_its_eyes_at_0_5_m():
    cam = load_camera()
    assert 74.0 <= cam.hfov_deg <= 120.0
    # a 150 mm face at 0.1 m fits across; the 63 mm eye spacing is >= 40 px at 0.5 m
    assert 2 * 0.1 * math.tan(math.radians(cam.hfov_deg) / 2) >= 0.150
    assert cam.fx * 0.063 / 0.5 >= 39.5
    # the file's numbers are the module's: 1.8 mm lens over 5.67 um output pixels
    assert cam.fx == pytest.approx(1.8e-3 / (2592 * 1.4e-6 / 640), rel=1e-3)


def _with(tmp_path, old, new):
    p = tmp_path / "camera.yaml"
    text = CAMERA_FILE.read_text()
    assert old in text
    p.write_text(text.replace(old, new))
    return p


@pytest.mark.parametrize("old,new,words", [
    ("data: [317.5, 0.0, 319.5, 0.0, 317.5,", "data: [1411.0, 0.0, 319.5, 0.0, 1411.0,",
     ["horizontal field of view 74..120 deg", "25.6 deg"]),
    ("data: [317.5, 0.0, 319.5, 0.0, 317.5,", "data: [317.5, 0.0, 153.2, 0.0, 317.5,",
     ["principal point within 10%", "(153.2, 239.5)"]),
    ("data: [0.0, 0.0, 0.0, 0.0, 0.0]", "data: [-3.0, 0.0, 0.0, 0.0, 0.0]",
     ["k1 within -1..1", "-3"]),
    ("image_width: 640", "image_width: 100", ["image_width", "320..1920 px", "100"]),
], ids=["the seed's 6 mm lens", "off-centre", "distortion", "too small"])
def test_a_camera_file_outside_its_ranges_is_refused_naming_expected_and_found(tmp_path, old, new, words):
    with pytest.raises(DataFileError) as e:
        load_camera(_with(tmp_path, old, new))
    for w in words:
        assert w in str(e.value)


def test_a_lens_distortion_is_rendered_and_undone_the_same_way(tmp_path):
    """The simulated camera renders a calibrated lens's distortion; the pipeline's pinhole
    image of that frame is the undistorted render."""
    from robobk.config.poses import load_poses
    from robobk.plants import CameraFrame
    from robobk.plants.drake import DrakePlant, DrakePlantOptions
    from robobk.vision.pipeline import Vision

    base = load_camera()
    lens = base.with_intrinsics(base.fx, base.fy, base.cx, base.cy, dist=(-0.12, 0.02, 0, 0, 0))
    path = tmp_path / "lens.yaml"
    save_camera(lens, path)
    q = load_poses()["detect"]
    frames = {}
    for name, f in (("pinhole", None), ("lens", str(path))):
        plant = DrakePlant(options=DrakePlantOptions(camera_file=f), q0=q)
        frames[name] = plant.camera_frame().image.astype(float)
    interior = (slice(60, 420), slice(80, 560))
    raw_diff = np.abs(frames["lens"] - frames["pinhole"])[interior].mean()
    v = Vision(camera=load_camera(path))
    undone = v.pixels(CameraFrame(0.0, frames["lens"].astype(np.uint8))).astype(float)
    undone_diff = np.abs(undone - frames["pinhole"])[interior].mean()
    assert raw_diff > 3 * undone_diff and undone_diff < 4.0, (raw_diff, undone_diff)
