"""H7 on pixels, a false face of the person's own shape: another face whose shape is the
person's (a caregiver of like face, a photograph of the person) beside the seat never becomes
the target — the target is the face at the person's place, not the face of the person's
shape — and a picture of the person as the camera sees the person, drawn over the face
(the campaign's ``lookalike_face``), places the mouth across the approach, never deeper than
the placement's bound (the mouth is triangulated from the arm's own motion)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from robobk.campaign.inject import FaultyPlant, with_lookalike_face
from robobk.campaign.scenarios import Fault, draw_scenario, fault_kinds_for, missing_faults
from robobk.plants import CameraFrame
from robobk.vision.camera import load_camera
from robobk.vision.target import TargetParams, TargetSelector, face_shape

from ..safety.test_campaign_lighting import _Camera as _LitCamera
from .test_vision_false_face import _face


def test_a_face_of_the_persons_own_shape_beside_the_seat_is_never_the_target():
    cam = load_camera()
    where = {}                                       # each face's mouth, placed (base frame)

    def face_at(y_m):
        f = _face(52.0)                              # the same landmarks: the same shape
        where[id(f)] = np.array([0.25, y_m, 0.30])
        return f

    sel = TargetSelector(TargetParams(), seat_W=(0.25, 0.0, 0.30),
                         place=lambda f, q: where[id(f)], shape=lambda f: face_shape(cam, f),
                         lost_s=0.5)
    person, twin = face_at(0.0), face_at(0.10)       # the twin 0.1 m aside: out of the seat
    assert face_shape(cam, twin) == face_shape(cam, person)
    assert sel.choose([twin], None, 0.0) == []      # before the person is held: not in the seat
    assert sel.choose([twin, person], None, 0.1) == [person] and sel.others == [twin]
    sel.confirmed(person)
    # held: a face of the same shape 7 cm from the followed mouth, inside the seat region,
    # is another face (no shape test can tell it; its place does)
    near = face_at(-0.07)
    assert sel.in_seat(where[id(near)]) and sel.choose([near], None, 0.2) == []
    assert sel.shape_rejects == 0 and sel.others == [near]
    assert sel.choose([near, twin], None, 0.8) == [] and "does not switch" in sel.alarm
    back = face_at(0.005)
    assert sel.choose([near, back], None, 0.9) == [back] and sel.alarm is None   # the person


def _frame(image, mouth_px=(300.0, 220.0), distance_m=0.2, t=0.0):
    return CameraFrame(t, image, {"mouth_px": mouth_px, "mouth_distance_m": distance_m})


def test_the_lookalike_is_the_persons_pixels_as_seen_drawn_beside():
    rng = np.random.default_rng(0)
    img = rng.integers(0, 255, (480, 640, 3), dtype=np.uint8)
    out = with_lookalike_face(_frame(img), 40.0).image
    assert not np.array_equal(out, img)
    rows, cols = np.nonzero(np.any(out != img, axis=2))
    y0, y1 = rows.min(), rows.max() + 1
    x0, x1 = cols.min(), cols.max() + 1
    assert y0 < 220 < y1 and x0 < 340 < x1          # around the mouth, moved 40 px
    assert np.array_equal(out[y0:y1, x0:x1], img[y0:y1, x0 - 40:x1 - 40])
    assert np.array_equal(with_lookalike_face(_frame(img), -40.0).image[y0:y1, x0 - 80:x1 - 80],
                          img[y0:y1, x0 - 40:x1 - 40])
    # its size is the face's at its distance: twice as far, half as wide
    far = with_lookalike_face(_frame(img, distance_m=0.4), 40.0).image
    fcols = np.nonzero(np.any(far != img, axis=2))[1]
    assert fcols.max() - fcols.min() == pytest.approx((x1 - x0) / 2, abs=40)
    # no face in view: nothing drawn; the simulated sensor's report is moved instead
    assert with_lookalike_face(CameraFrame(0.0, img, {"mouth_px": None}), 40.0).image is img
    moved = with_lookalike_face(_frame(None), 40.0)
    assert moved.truth["mouth_px"] == (340.0, 220.0) and moved.image is None


class _Camera(_LitCamera):
    """Below the layer under test: a plant whose camera shows random pixels, a face at 0.2 m."""

    def __init__(self):
        super().__init__()
        self.image = np.random.default_rng(1).integers(0, 255, (480, 640, 3), dtype=np.uint8)

    def camera_frame(self):
        return _frame(self.image.copy(), t=self.t)


def test_the_plant_layer_draws_the_lookalike_while_the_fault_lasts_on_pixels_only():
    assert "lookalike_face" in fault_kinds_for("drake", "pixels")
    assert "lookalike_face" in missing_faults("drake") and "lookalike_face" in missing_faults("sim")
    drawn = [f for i in range(300) for f in draw_scenario(5, i, "drake", "pixels").faults
             if f.kind == "lookalike_face"]
    assert drawn and all(-60.0 <= f.size <= 60.0 for f in drawn)
    inner = _Camera()
    plant = FaultyPlant(inner, [Fault("lookalike_face", 1.0, 2.0, size=30.0)])
    before = plant.camera_frame().image
    plant.advance(1.5)
    during = plant.camera_frame()
    plant.advance(2.0)
    after = plant.camera_frame().image
    assert np.array_equal(before, inner.image) and np.array_equal(after, inner.image)
    assert np.array_equal(during.image, with_lookalike_face(_frame(inner.image), 30.0).image)
    assert during.truth["mouth_px"] == (300.0, 220.0)         # the truth is the person's


@pytest.fixture(scope="module")
def scene():
    from robobk.config.poses import load_poses
    from robobk.feeding.actions import load_feeding_params
    from robobk.plants.drake import DrakePlant

    detect = np.asarray(load_poses()["detect"], float)
    return DrakePlant(q0=detect), detect, load_feeding_params()


def place_through(scene, change, held_through=False):
    """The face search's views (centred, J1 ± parallax_deg, centred), each frame through
    ``change`` (the person held before it, or through it too: ``held_through``):
    (the placement, the mouth's truth, the approach's direction)."""
    from robobk.vision.perception import CameraPerception
    from robobk.vision.triangulate import MouthPlacer

    plant, detect, params = scene
    plant.reset(q0=detect)
    per = CameraPerception(arm=plant.arm)
    frame = plant.camera_frame()
    for i in range(6):                                 # the person, held
        seen = per.face(change(replace(frame, time=0.1 * i)) if held_through
                        else replace(frame, time=0.1 * i), detect)
    near = np.asarray(seen.position_W, float)
    placer = MouthPlacer(per.camera, params.placement)
    d = math.radians(params.placement.parallax_deg)
    for q in (detect, detect + [d, 0, 0, 0], detect - [d, 0, 0, 0], detect):
        plant.q = np.array(q, float)
        plant.refresh_scene()
        per.moved()
        f = plant.camera_frame()
        view = per.view(change(f), q, near)
        if view is not None:
            placer.add(*view)
    u = np.asarray(plant.scenario.feeding.approach_direction, float)
    u = u / np.linalg.norm(u)
    return placer.place(u, params.placement_error_mm / 1000.0), np.asarray(f.truth["mouth_W"]), u


def test_a_picture_of_the_person_over_the_face_places_the_mouth_beside_never_deeper(scene):
    out, truth, u = place_through(scene, lambda f: with_lookalike_face(f, 30.0))
    assert out.ok, out.reason
    err = out.point - truth
    deep_mm = -1000.0 * float(err @ u)                 # + : beyond the mouth, towards the person
    side_mm = 1000.0 * float(np.linalg.norm(err - (err @ u) * u))
    assert deep_mm <= scene[2].placement_error_mm, deep_mm
    # the picture's mouth, 30 px beside at ~0.17 m (fx 317.5): ~16 mm across the approach,
    # which puts the waiting spoon no nearer the mouth than the stand-off
    assert 8.0 <= side_mm <= 25.0, side_mm


def test_a_picture_of_the_person_far_beside_the_face_refuses_the_placement(scene):
    out, _, _ = place_through(scene, lambda f: with_lookalike_face(f, -60.0))
    assert not out.ok and "views disagree" in out.reason
