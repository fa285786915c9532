"""H7 on pixels: a face that takes the person's place in the image (the campaign's false face,
a picture drawn over most of the person's face) never becomes the target, in the tracked
frames or in the placement's views; the person lost with it in view pauses the arm."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from robobk.campaign.inject import _with_false_face
from robobk.config.poses import load_poses
from robobk.vision.target import face_shape

DETECT = np.asarray(load_poses()["detect"], float)


def _scene():
    from robobk.plants.drake import DrakePlant
    from robobk.vision.perception import CameraPerception

    plant = DrakePlant(q0=DETECT)
    frame = plant.camera_frame()
    return plant, frame, CameraPerception(arm=plant.arm)


def _hold(per, frame, n=6):
    for i in range(n):                       # the person, tracked and confirmed at the seat
        seen = per.face(replace(frame, time=0.1 * i), DETECT)
    assert seen is not None and per.vision.target.held
    return seen


def test_a_false_face_over_the_person_is_reported_never_the_target_and_pauses():
    plant, frame, per = _scene()
    real = _hold(per, frame)
    fake = _with_false_face(frame, -14.5)     # the campaign's scenario 37 (seed 1) before the fix
    seen = [per.face(replace(fake, time=0.6 + 0.1 * i), DETECT) for i in range(10)]
    assert all(s is None for s in seen), [(s.u, s.v) for s in seen if s]
    assert per.vision.target.shape_rejects >= 10
    assert len(per.other_faces) == 1 and per.target_alarm and "does not switch" in per.target_alarm
    # the person's own face, seen again, is the target again (confirmed again by the filter)
    back = [per.face(replace(frame, time=2.0 + 0.1 * i), DETECT) for i in range(6)][-1]
    assert back is not None and abs(back.u - real.u) < 2.0 and per.target_alarm is None


def test_the_false_face_gives_no_placement_view():
    plant, frame, per = _scene()
    seen = _hold(per, frame)
    near = np.asarray(seen.position_W, float)
    assert per.view(replace(frame, time=0.7), DETECT, near) is not None
    assert per.view(replace(_with_false_face(frame, -14.5), time=0.8), DETECT, near) is None


def test_the_false_face_differs_in_shape_beyond_the_tolerance_the_person_keeps():
    """What the rule measures: the picture is seen frontally, the person's face from above,
    at every view of the placement (J1 ±15°) — measured in the image a camera turned to look
    straight at the face reads (as the views do)."""
    import cv2

    from robobk.vision.face import FaceParams, MeshFaceDetector
    from robobk.vision.triangulate import rectifying_homography

    plant, frame, per = _scene()
    seen = _hold(per, frame)
    near = np.asarray(seen.position_W, float)
    cam, det = per.camera, MeshFaceDetector(FaceParams(track=False))
    tol = per.vision.params.target.view_shape_tol
    shapes = {"person": [], "picture": []}
    for dj in (0.0, 15.0, -15.0):
        q = DETECT + np.radians([dj, 0, 0, 0])
        plant.reset(q0=q)
        frame = plant.camera_frame()
        side = per._side_scale(q, near)
        for who, f in (("person", frame), ("picture", _with_false_face(frame, -14.5))):
            face = det.detect(f.image, fx=cam.fx)[0]
            H = rectifying_homography(cam, face.mouth)
            again = det.detect(cv2.warpPerspective(f.image, H, (cam.width, cam.height)), fx=cam.fx)[0]
            shapes[who].append(face_shape(cam, again) * side)
    person, picture = np.array(shapes["person"]), np.array(shapes["picture"])
    assert np.all(np.abs(person / person[0] - 1) <= tol), person
    assert np.all(picture / person[0] - 1 > tol), (person, picture)


def _face(mouth_below_px, eye_half_px=30.0, centre=(319.5, 239.5)):
    """A face's landmarks as the mesh reports them: the eye centres and the mouth."""
    from robobk.vision.face import EYE_L, EYE_R, Face

    pts = np.zeros((468, 2))
    cx, cy = centre
    pts[list(EYE_L)] = (cx - eye_half_px, cy)
    pts[list(EYE_R)] = (cx + eye_half_px, cy)
    mouth = (cx, cy + mouth_below_px)
    return Face((cx - 60, cy - 60, 120, 120), mouth, 0.9, eyes=(cx, cy), landmarks=pts)


def test_once_held_a_face_of_another_shape_at_the_persons_place_is_not_the_target():
    from robobk.vision.camera import load_camera
    from robobk.vision.target import TargetParams, TargetSelector

    cam = load_camera()
    sel = TargetSelector(TargetParams(), seat_W=(0.3, 0.0, 0.3),
                         place=lambda f, q: np.array([0.3, 0.0, 0.3]),
                         shape=lambda f: face_shape(cam, f))
    person = _face(52.0)
    assert sel.choose([person], None, 0.0) == [person]
    sel.confirmed(person)
    for t in (0.1, 0.2):                                   # the person's shape drifts slowly
        assert sel.choose([_face(52.0 + 10 * t)], None, t)
    picture = _face(62.0)                                  # 18 % off: a picture over the face
    assert sel.choose([picture], None, 0.3) == [] and sel.others == [picture]
    assert sel.shape_rejects == 1
    assert sel.choose([_face(54.0)], None, 0.4)            # the person again
