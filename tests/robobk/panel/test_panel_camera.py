"""The panel's camera view: each frame drawn with its own detections only (robobk.panel.camera)."""

import cv2
import numpy as np
from skimage import data

from robobk.panel.camera import OTHER, PERSON, Detections, overlay, perceived
from robobk.plants import CameraFrame
from robobk.vision.face import Face


def _frame(t, image=None):
    return CameraFrame(t, np.full((480, 640, 3), 90, np.uint8) if image is None else image, {})


def _pixels(img, colour, box=None):
    """How many pixels of ``img`` (inside ``box`` x, y, w, h) are exactly ``colour``."""
    if box is not None:
        x, y, w, h = (int(round(v)) for v in box)
        img = img[max(0, y - 4):y + h + 5, max(0, x - 4):x + w + 5]
    return int(np.all(img == colour, axis=-1).sum())


FACE = Face((100.0, 100.0, 120.0, 140.0), (160.0, 200.0), 0.9)


def test_the_overlay_of_frame_n_uses_only_frame_ns_detections():
    f1, f2 = _frame(1.0), _frame(1.1)
    det1 = Detections(1, 1.0, (FACE,), True, FACE)
    assert _pixels(overlay(f1, 1, det1), PERSON, FACE.box) > 300     # its own frame: drawn
    assert _pixels(overlay(f2, 2, det1), PERSON) == 0                 # the next frame: not
    stale = Detections(2, 1.0, (FACE,), True, FACE)       # numbered 2, but made of frame 1's
    assert _pixels(overlay(f2, 2, stale), PERSON) == 0
    assert _pixels(overlay(f2, 2, None), PERSON) == 0


def _two_faces():
    face = cv2.resize(data.astronaut(), (320, 320))
    img = np.full((480, 640, 3), 200, np.uint8)
    img[80:400, :320], img[80:400, 320:] = face, face
    return img


def test_the_view_marks_the_person_the_target_rule_chose_and_the_others_as_not_the_person():
    """Faces the detector found on pixels; the person is the one the target rule puts in the
    seat (robobk.vision.target), the other is drawn as not the person."""
    from robobk.vision.pipeline import Vision
    from robobk.vision.target import TargetParams, TargetSelector

    v = Vision()
    # the seat is on the left: a face is placed by its mouth pixel (the rule's own geometry
    # is tested with the selector; here only its choice is drawn)
    v.target = TargetSelector(TargetParams(), seat_W=(0.07, 0.0, 0.0),
                              place=lambda f, q: np.array([f.mouth[0] / 2000, 0.0, 0.0]))
    frame = _frame(3.0, _two_faces())
    faces = v.faces(frame, q=np.zeros(4))
    assert len(faces) == 2, faces
    det = perceived(v, frame, 7)
    assert det.decided and det.target is not None and det.target.mouth[0] < 320
    other = next(f for f in det.faces if f is not det.target)
    img = overlay(frame, 7, det)
    assert _pixels(img, PERSON, det.target.box) > 300 and _pixels(img, OTHER, other.box) > 300
    assert _pixels(img, OTHER, det.target.box) < _pixels(img, OTHER, other.box) / 4
    # vision has not looked at the next frame: nothing of frame 7 is taken for it
    assert perceived(v, _frame(3.1, frame.image), 8) is None


def test_the_food_region_is_drawn_from_the_food_detector_of_that_frame():
    from types import SimpleNamespace

    from robobk.vision.food import FoodDetection
    from robobk.vision.pipeline import Looked

    ring = np.array([[320 + 80 * np.cos(a), 300 + 40 * np.sin(a)]
                     for a in np.linspace(0, 2 * np.pi, 24, endpoint=False)])
    food = FoodDetection(True, 0.4, (320.0, 300.0), None, ring)
    v = SimpleNamespace(looked=Looked(5.0, []), looked_food=(5.0, food))
    det = perceived(v, _frame(5.0), 1)
    assert det.food is food
    from robobk.panel.camera import FOOD
    assert _pixels(overlay(_frame(5.0), 1, det), FOOD) > 200
    v.looked_food = (4.9, food)                   # the food of an older frame: not drawn
    assert perceived(v, _frame(5.0), 1).food is None
    v.looked = Looked(4.9, [FACE])                 # vision last looked at an older frame
    assert perceived(v, _frame(5.0), 1) is None


def test_the_panels_own_look_is_judged_by_the_target_rule_without_changing_it():
    """The frames the actions' vision did not look at: the panel asks the same rule which
    face is the person (judge), and the rule's state (held target, its place) is untouched."""
    from robobk.vision.target import TargetParams, TargetSelector

    sel = TargetSelector(TargetParams(), seat_W=(0.3, 0.0, 0.3),
                         place=lambda f, q: np.array([0.3 + f.mouth[0] / 1000, 0.0, 0.3]))
    person, carer = Face((0, 0, 9, 9), (0.0, 0.0), 0.9), Face((0, 0, 9, 9), (200.0, 0.0), 0.99)
    assert sel.judge([carer, person], None) == (person, [carer])
    assert sel.target is None and sel.others == [] and not sel.held
    sel.choose([person], None, 0.0)
    sel.confirmed(person)                                  # held at mouth u = 0
    moved = Face((0, 0, 9, 9), (50.0, 0.0), 0.9)          # 5 cm from it: still in the seat
    before = (sel.target_W.copy(), sel.target, list(sel.others))
    assert sel.judge([moved, carer], None) == (moved, [carer])
    assert (sel.target_W == before[0]).all() and sel.target is before[1] and sel.others == before[2]
    far = Face((0, 0, 9, 9), (75.0, 0.0), 0.9)            # 7.5 cm from the held place: not it
    assert sel.judge([far], None) == (None, [far])
