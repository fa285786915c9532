"""The mouth placed from the arm's own motion (robobk/vision/triangulate.py, docs/vision.md).

Synthetic projections through the arm's own camera poses (the kinematics at the joints the
face search visits, the calibrated mount): exact pixels give the point back, noisy ones the
predicted covariance; the face search's views, fused placement and refusals (u10) on the
ideal plant with a stand-in perception that projects a known mouth.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from robobk.config.poses import load_poses
from robobk.config.scenario import default_scenario
from robobk.feeding.actions import Meal, SearchFace, load_feeding_params
from robobk.plants import CameraFrame
from robobk.plants.ideal import IdealPlant
from robobk.vision.camera import camera_pose, load_camera
from robobk.vision.perception import FaceDetection
from robobk.vision.triangulate import (MouthPlacer, PlacementParams, agree, fuse, geometry,
                                       map_back, mono_estimate, project_W, ray_W,
                                       rectifying_homography, sigma_along, triangulate,
                                       triangulation_covariance)

CAM = load_camera()
DETECT = load_poses()["detect"]
U = np.array([-1.0, 0.0, 0.0])                  # the approach direction (mouth -> spoon)


def arm_poses(deg=(0.0, 15.0, -15.0, 0.0)):
    return [camera_pose(DETECT + np.radians([d, 0, 0, 0]), CAM) for d in deg]


def mouth_in_front(dist=0.17):
    X = arm_poses((0.0,))[0]
    return X[:3, 3] + X[:3, 2] * dist


def test_exact_projections_from_the_arms_poses_give_the_point_back():
    rng = np.random.default_rng(3)
    poses = arm_poses()
    for _ in range(20):
        p = mouth_in_front(rng.uniform(0.12, 0.4)) + rng.uniform(-0.02, 0.02, 3)
        o, d = zip(*(ray_W(CAM, X, project_W(CAM, X, p)) for X in poses))
        assert np.allclose(triangulate(o, d), p, atol=1e-9)


def test_pixel_noise_gives_the_predicted_covariance():
    rng = np.random.default_rng(1)
    poses, p, sigma = arm_poses(), mouth_in_front(), 1.0
    px = [project_W(CAM, X, p) for X in poses]
    C = triangulation_covariance(CAM, poses, px, sigma)
    errs = []
    for _ in range(3000):
        o, d = zip(*(ray_W(CAM, X, uv + rng.normal(0, sigma, 2)) for X, uv in zip(poses, px)))
        errs.append(triangulate(o, d) - p)
    errs = np.array(errs)
    assert abs(errs.mean(axis=0) @ U) < 0.1 * sigma_along(C, U)     # least squares: nearly unbiased
    # the measured spread along the approach (the depth) is the predicted one, within 6 %
    measured = float(np.std(errs @ U))
    assert measured == pytest.approx(sigma_along(C, U), rel=0.06)
    assert np.allclose(np.cov(errs.T), C, atol=0.1 * np.abs(C).max())


def test_a_longer_baseline_places_the_point_better():
    p = mouth_in_front()
    s = [sigma_along(triangulation_covariance(CAM, arm_poses((0, d, -d)),
                                              [project_W(CAM, X, p) for X in arm_poses((0, d, -d))],
                                              1.0), U) for d in (5.0, 15.0)]
    assert s[1] < s[0] / 2.5


def test_geometry_baseline_and_angle_of_the_sweep():
    p = mouth_in_front()
    o, d = zip(*(ray_W(CAM, X, project_W(CAM, X, p)) for X in arm_poses()))
    base, ang = geometry(o, d)
    assert 0.04 < base < 0.06 and 10.0 < ang < 20.0         # J1 ±15° at the detect pose
    o, d = zip(*(ray_W(CAM, X, project_W(CAM, X, p)) for X in arm_poses((0.0, 0.0))))
    assert geometry(o, d) == (0.0, pytest.approx(0.0, abs=1e-5))


def test_mono_estimate_is_uncertain_along_the_ray_only():
    X = arm_poses((0.0,))[0]
    p = mouth_in_front(0.2)
    q, C = mono_estimate(CAM, X, p, 0.05, 1.0)
    d = (p - X[:3, 3]) / 0.2
    assert np.allclose(q, p)
    assert sigma_along(C, d) == pytest.approx(0.05 * 0.2)
    assert sigma_along(C, np.cross(d, [0, 0, 1])) == pytest.approx(0.2 / CAM.fx)


def test_fusion_weighs_by_the_inverse_variances_and_the_gate_refuses_disagreement():
    a = (np.zeros(3), np.diag([1.0, 1.0, 1.0]) * 1e-6)
    b = (np.array([0.003, 0.0, 0.0]), np.diag([4.0, 1.0, 1.0]) * 1e-6)
    x, C = fuse([a, b])
    assert x[0] == pytest.approx(0.003 * 1 / 5) and C[0, 0] == pytest.approx(0.8e-6)
    assert agree(a, b, 3.0, [1, 0, 0])[0]                  # 3 mm over σ √5 mm: 1.3 σ
    far = (np.array([0.02, 0.0, 0.0]), b[1])
    ok, m = agree(a, far, 3.0, [1, 0, 0])
    assert not ok and m == pytest.approx(20 / math.sqrt(5), rel=1e-6)


def test_rectifying_looks_straight_at_the_pixel_and_maps_back():
    H = rectifying_homography(CAM, (500.0, 100.0))
    c = H @ np.array([500.0, 100.0, 1.0])
    assert np.allclose(c[:2] / c[2], (CAM.cx, CAM.cy), atol=1e-6)
    assert np.allclose(map_back(H, (CAM.cx, CAM.cy)), (500.0, 100.0), atol=1e-6)


def views_of(p, poses, mono_deep_m=0.0, shift=None, quality=(52.0, 3.3)):
    placer = MouthPlacer(CAM, PlacementParams(sigma_px=1.0))
    for i, X in enumerate(poses):
        uv = project_W(CAM, X, p) + (shift if shift is not None and i == 2 else 0.0)
        placer.add(X, uv, p - U * mono_deep_m, quality if i == 1 else (52.0, 3.3))
    return placer


def test_the_placer_fuses_the_triangulated_mouth_with_the_eyes_cue():
    p = mouth_in_front()
    # the eyes' cue 4 mm short (the deep side is the cap's: test below)
    out = views_of(p, arm_poses(), mono_deep_m=-0.004).place(U, 0.01)
    assert out.ok, out.reason
    assert np.allclose(out.triangulated, p, atol=1e-9)
    assert -0.004 < -(out.point - p) @ U < 0.0       # between the two, nearer the triangulation
    assert out.views == 4 and out.residual_px < 1e-6 and out.sigma_mm < 10 / 2.58


def test_the_fused_mouth_is_never_placed_far_beyond_the_views():
    """The deep cap: an eyes' cue that puts the mouth deep (a head turned away foreshortens the
    eye spacing), trusted more than the views, pulls the fused mouth at most deep_cap_sigma of
    the triangulation's σ beyond the triangulated mouth."""
    p = mouth_in_front()
    deep = {}
    for cap in (1.0, 5.0):
        placer = MouthPlacer(CAM, PlacementParams(sigma_px=3.0, eye_spacing_rel_sigma=0.001,
                                                  deep_cap_sigma=cap))
        for X in arm_poses():
            placer.add(X, project_W(CAM, X, p), p - U * 0.015)
        out = placer.place(U, 0.05)
        assert out.ok, out.reason
        tri_sigma = sigma_along(triangulation_covariance(CAM, [v[0] for v in placer.views],
                                                         [v[1] for v in placer.views], 3.0), U)
        deep[cap] = (-(out.point - p) @ U, tri_sigma, out.capped_mm)
    (d1, s1, c1), (d5, _, c5) = deep[1.0], deep[5.0]
    assert d1 == pytest.approx(s1, abs=1e-6) and c1 > 0       # drawn back to 1 σ of the views
    assert c5 == 0 and d5 > d1 + 0.003                        # a wide cap leaves the eyes' cue


@pytest.mark.parametrize("case, words", [
    ("two views", "2 good view(s) of the face, 3 needed"),
    ("no baseline", "poor geometry"),
    ("a view moved", "the views disagree"),
    ("a false face", "the cues disagree"),
    ("a tight bound", "exceeds feeding.placement_error_mm"),
    ("a dark image", "the image is too poor: the face's contrast 8.6 grey levels"),
    ("a noisy image", "contrast / noise 1.7 (at least 3)"),
])
def test_the_placer_refuses_what_cannot_meet_the_bound(case, words):
    p = mouth_in_front()
    poses, deep, shift, bound, quality = arm_poses(), 0.0, None, 0.01, (52.0, 3.3)
    if case == "two views":
        poses = poses[:2]
    elif case == "no baseline":
        poses = arm_poses((0.0, 0.0, 1.0))
    elif case == "a view moved":
        shift = np.array([30.0, 0.0])
    elif case == "a false face":
        deep = 0.03
    elif case == "a tight bound":
        bound = 0.0005
    elif case == "a dark image":          # the rendered face backlit at 0.15 of the light
        quality = (8.6, 1.3)
    elif case == "a noisy image":         # dim at 0.2: contrast enough, but mostly noise
        quality = (13.0, 7.6)
    out = views_of(p, poses, deep, shift, quality).place(U, bound)
    assert not out.ok and out.point is None and words in out.reason, out.reason


# -- the face search: the views, the fused placement, the pause ---------------------------------

class ProjectingPerception:
    """Stands in for the detectors: projects a known mouth through the camera at each frame's
    joints (the test's truth; the action under test sees only what a detector would report)."""

    name = "camera"

    def __init__(self, mouth_W, mono_deep_m=0.0, view_shift_px=0.0, quality=(52.0, 3.3)):
        self.camera, self.mouth = CAM, np.asarray(mouth_W, float)
        self.mono_deep, self.shift, self.quality = mono_deep_m, view_shift_px, quality
        self.views = []

    def moved(self):
        pass

    def expects_face(self, q, point_W):
        return True

    def face(self, frame, q):
        X = camera_pose(q, CAM)
        u, v = project_W(CAM, X, self.mouth)
        return FaceDetection(u, v, (float(u - CAM.cx), float(CAM.cy - v)), 0.17,
                             tuple(self.mouth - U * self.mono_deep), None)

    def view(self, frame, q, near_W):
        X = camera_pose(q, CAM)
        uv = project_W(CAM, X, self.mouth) + [self.shift * (len(self.views) % 2), 0.0]
        self.views.append(np.array(q, float))
        return X, uv, self.mouth - U * self.mono_deep, self.quality


def search(perception, params=None):
    """Run X4's action on the ideal plant until it offers a signal: (signal, data, meal, plant)."""
    mouth = perception.mouth
    params = params or load_feeding_params()
    plant = IdealPlant(q0=DETECT, frame_source=lambda t, q: CameraFrame(t, None, {}))
    meal = Meal(bites=1, poses=load_poses(), scenario=default_scenario(), params=params,
                perception=perception)
    out = []
    ctx = SimpleNamespace(plant=plant, place="X4", action_name="search_face", now=plant.now,
                          emit=lambda s, **d: out.append((s, d)))
    act = SearchFace(meal)
    act.start(ctx)
    while not out and plant.now() < 60.0:
        plant.advance(0.02)
        for ev in plant.events():
            act.on_plant_event(ctx, ev)
        act.tick(ctx)
    assert out, "no signal"
    assert np.allclose(mouth, perception.mouth)
    return out[0][0], out[0][1], meal, plant


def test_the_face_search_places_the_mouth_from_views_along_joint_1():
    mouth = mouth_in_front()
    p = ProjectingPerception(mouth, mono_deep_m=0.004)
    params = load_feeding_params()
    sig, data, meal, _ = search(p, replace(params, placement=replace(params.placement, sigma_px=0.5)))
    assert sig == "u4" and data["placement"]["ok"], data
    # the views: centred, joint 1 turned +15° and -15°, and back (the kinematics give the poses)
    j1 = [math.degrees(q[0] - DETECT[0]) for q in p.views]
    assert j1 == pytest.approx([0.0, 15.0, -15.0, 0.0], abs=0.5)
    placed = np.asarray(meal.face.position_W)
    assert np.allclose(meal.mouth, placed)
    # the eyes' cue said 4 mm deep; the fused mouth is nearer the truth than that
    assert abs((placed - mouth) @ U) < 0.002
    assert meal.placement.ok and meal.placement.views == 4


@pytest.mark.parametrize("perception, words", [
    (dict(view_shift_px=15.0), "the views disagree"),
    (dict(mono_deep_m=0.03), "the cues disagree"),
    (dict(quality=(6.2, 1.2)), "the image is too poor"),
])
def test_a_placement_that_cannot_meet_the_bound_pauses_before_the_approach(perception, words):
    p = ProjectingPerception(mouth_in_front(), **perception)
    sig, data, meal, _ = search(p)
    assert sig == "u10", (sig, data)
    assert "feeding.placement_error_mm" in data["reason"] and words in data["reason"]
    assert len(p.views) == 8                     # tried twice (one retry), then paused
    assert not meal.placement.ok


def test_rendered_placements_stay_within_the_configured_bound():
    # the vision benchmark's measurement (benchmarks/vision.py, 340 samples there) at a small
    # size: the face search's four views rendered by the Drake camera over the campaign's seat
    # range, sway, head turns and light, read by the detectors
    from benchmarks.vision import placement_samples
    from robobk.plants.drake import DrakePlant

    params = load_feeding_params()
    plant = DrakePlant(q0=DETECT)
    lean_mm = 1000 * plant.person.script.bite_reach_m - plant.scenario.feeding.stand_off_mm
    rows = placement_samples(plant, 8, seed=5)
    placed = [r for r in rows if not r["refused"]]
    assert len(placed) >= 6, rows
    for r in placed:
        assert None not in (r["mono"], r["tri"], r["fused"]), r
        # the term pays for the deep side; a short placement may not leave the person's lean
        assert r["fused"] <= params.placement_error_mm, r
        assert r["fused"] >= -lean_mm, r
        assert r["residual_px"] <= params.placement.max_residual_px


@pytest.mark.parametrize("kind, level, poor", [
    (None, 1.0, False), ("dim", 0.4, False), ("dim", 0.15, True),
    ("backlit", 0.4, False), ("backlit", 0.12, True),
])
def test_a_dim_or_backlit_face_is_too_poor_to_place_from(kind, level, poor):
    """The rendered face under the campaign's lighting (robobk.sim.lighting), read by the
    detector: even light and mild changes pass the placement's image gate, a dark room and a
    strong backlight do not (the face may still be found)."""
    from robobk.plants.drake import DrakePlant
    from robobk.sim.lighting import relight
    from robobk.vision.face import FaceParams, MeshFaceDetector
    from robobk.vision.quality import face_quality

    global _RENDERED
    if _RENDERED is None:
        _RENDERED = DrakePlant(q0=DETECT).camera_frame().image
    img = _RENDERED if kind is None else relight(_RENDERED, kind, level, seed=3)
    faces = MeshFaceDetector(FaceParams(track=False)).detect(img, fx=CAM.fx)
    p = load_feeding_params().placement
    placer = MouthPlacer(CAM, p)
    if faces:
        placer.add(np.eye(4), faces[0].mouth, None, face_quality(img, faces[0].box))
    out = placer.place(U, 0.01)
    assert ("the image is too poor" in out.reason) == poor, (faces and face_quality(img, faces[0].box), out.reason)


_RENDERED = None


def test_a_rendered_view_carries_its_face_quality():
    """CameraPerception.view measures the face it read (the placer's image gate needs it)."""
    from dataclasses import replace as _r

    from robobk.plants.drake import DrakePlant
    from robobk.sim.lighting import relight
    from robobk.vision.perception import CameraPerception, mouth_point

    plant = DrakePlant(q0=DETECT)
    frame = plant.camera_frame()
    per = CameraPerception(arm=plant.arm)
    face = [f for f in per.vision.faces(frame) if f.eyes is not None][0]
    near, _ = mouth_point(per.camera, DETECT, face, plant.arm)
    good = per.view(frame, DETECT, near)
    dark = per.view(_r(frame, image=relight(frame.image, "dim", 0.15, seed=1)), DETECT, near)
    p = load_feeding_params().placement
    assert good[3][0] >= p.min_face_contrast and good[3][0] >= p.min_face_snr * good[3][1]
    assert dark is not None and dark[3][0] < p.min_face_snr * dark[3][1], dark[3]
