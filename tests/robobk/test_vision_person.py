"""The right person: every face from 40 px wide is found, the person is the face in the seat,
another face (a caregiver beside the seat) is reported and never becomes the target, and the
person lost with another face in view pauses the arm. The simulator's truth only judges here."""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from robobk.cli import main
from robobk.config.poses import load_poses
from robobk.vision.face import Face, FaceParams, MeshFaceDetector
from robobk.vision.target import TargetParams, TargetSelector


def _photo(name):
    """(RGB head photograph, its face box x, y, w, h): scikit-image's astronaut, matplotlib's
    Grace Hopper (both public domain, shipped in the wheels)."""
    import matplotlib
    from skimage import data

    if name == "astronaut":
        return data.astronaut()[40:220, 135:315], (43.0, 41.0, 94.0, 94.0)
    bgr = cv2.imread(str(Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"))
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)[60:430, 80:450], (87.0, 84.0, 200.0, 200.0)


def _composite(placed):
    """A 640 × 480 frame (scikit-image's coffee, a face-free photograph, as the background) with
    each ``(photo, face width px, x, y)`` pasted; returns the frame and the face boxes."""
    from skimage import data

    img = cv2.resize(data.coffee(), (640, 480), interpolation=cv2.INTER_AREA)
    boxes = []
    for name, width, x, y in placed:
        patch, (bx, by, bw, bh) = _photo(name)
        s = width / bw
        p = cv2.resize(patch, (round(patch.shape[1] * s), round(patch.shape[0] * s)),
                       interpolation=cv2.INTER_AREA)
        img[y:y + p.shape[0], x:x + p.shape[1]] = p
        boxes.append((x + bx * s, y + by * s, bw * s, bh * s))
    return img, boxes


def _found(box, faces):
    x, y, w, h = box
    return [f for f in faces if x <= f.box[0] + f.box[2] / 2 <= x + w
            and y <= f.box[1] + f.box[3] / 2 <= y + h and 0.5 * w <= f.box[2] <= 2 * w]


def test_every_face_from_40_px_wide_is_found_and_nothing_else():
    img, boxes = _composite([("astronaut", 40, 30, 40), ("grace_hopper", 44, 300, 60),
                             ("astronaut", 56, 480, 300), ("grace_hopper", 120, 120, 250)])
    faces = MeshFaceDetector(FaceParams(track=False)).detect(img)
    assert all(len(_found(b, faces)) == 1 for b in boxes), [f.box for f in faces]
    assert len(faces) == len(boxes)
    assert MeshFaceDetector(FaceParams(track=False)).detect(_composite([])[0]) == []


def test_vision_detect_json_reports_both_faces_of_a_two_person_photo(tmp_path, capsys):
    img, boxes = _composite([("astronaut", 150, 40, 80), ("grace_hopper", 70, 420, 120)])
    path = tmp_path / "two.png"
    cv2.imwrite(str(path), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    assert main(["vision", "detect", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    faces = [Face(tuple(f["box"]), tuple(f["mouth"]), f["confidence"]) for f in out["faces"]]
    assert len(faces) == 2 and all(len(_found(b, faces)) == 1 for b in boxes)


@pytest.mark.parametrize("body, what", [
    ("vision:\n  face:\n    blazeface: tiny\n", "blazeface must be one of back, short, full, found 'tiny'"),
    ("vision:\n  target:\n    seat_radius_m: 0\n", "seat_radius_m must be > 0, found 0"),
])
def test_bad_detector_or_target_settings_are_one_message(tmp_path, capsys, body, what):
    bad = tmp_path / "vision.yaml"
    bad.write_text(body)
    img = tmp_path / "x.png"
    cv2.imwrite(str(img), np.zeros((48, 64, 3), np.uint8))
    assert main(["vision", "detect", str(img), "--vision-file", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and what in err and "Traceback" not in err


def test_a_bad_caregiver_names_the_file_and_the_line(tmp_path):
    from robobk.errors import DataFileError
    from robobk.sim.person import load_person

    p = tmp_path / "p.yaml"
    p.write_text("person:\n  caregiver:\n    walk_s: 0\n")
    with pytest.raises(DataFileError) as err:
        load_person(p)
    assert str(p) in str(err.value) and "line 2" in str(err.value) and "walk_s" in str(err.value)


def _selector():
    # a face's placed mouth: 1 mm a pixel along y, at the seat's x and z
    return TargetSelector(TargetParams(seat_radius_m=0.08, match_m=0.06), (0.25, 0.0, 0.30),
                          lambda f, q: np.array([0.25, f.mouth[0] / 1000.0, 0.30]), lost_s=0.5)


def test_the_target_is_the_face_in_the_seat_held_and_never_another():
    sel = _selector()
    person = Face((0, 0, 50, 50), (10.0, 0.0), 0.80)
    carer = Face((0, 0, 50, 50), (200.0, 0.0), 0.99)         # more confident, 0.2 m aside
    assert sel.choose([carer, person], None, 0.0) == [person] and sel.others == [carer]
    sel.confirmed(person)
    assert sel.held
    # the person moved 3 cm: still the target; a face 7 cm from the person, in the seat,
    # is not (it is not the face followed), however confident
    moved = Face((0, 0, 50, 50), (40.0, 0.0), 0.8)
    assert sel.choose([moved], None, 0.1) == [moved]
    intruder = Face((0, 0, 50, 50), (-30.0, 0.0), 0.99)
    assert sel.choose([intruder], None, 0.2) == [] and sel.others == [intruder]
    assert sel.alarm is None                               # not lost for lost_s yet
    assert sel.choose([intruder], None, 0.7) == [] and "lost" in sel.alarm
    assert sel.choose([intruder, moved], None, 0.8) == [moved] and sel.alarm is None


def test_without_a_face_in_the_seat_there_is_no_target():
    sel = _selector()
    assert sel.choose([Face((0, 0, 50, 50), (150.0, 0.0), 0.99)], None, 0.0) == []
    assert sel.alarm is None and not sel.held              # nothing held: nothing to lose


@pytest.fixture(scope="module")
def carer_plant():
    from robobk.plants.drake import DrakePlant
    from robobk.sim.person import Caregiver, HeadMotion, PersonScript

    return DrakePlant(person=PersonScript(caregiver=Caregiver(), head_motion=HeadMotion((0, 0, 0))))


def _frames(plant, perception, q, n, dt=0.1):
    for _ in range(n):
        plant.advance(dt)
        frame = plant.camera_frame()
        yield frame, perception.face(frame, q)


def test_a_two_person_frame_shows_both_and_the_person_is_the_target(carer_plant):
    from robobk.vision.perception import CameraPerception

    q = np.array(load_poses()["detect"], float)
    q[0] += math.radians(25.0)                  # the sweep's 25°: the caregiver is in view too
    carer_plant.reset(q0=q, camera=True)
    perception = CameraPerception(bowl_W=carer_plant.bowl_W, arm=carer_plant.arm)
    for frame, det in _frames(carer_plant, perception, q, 4):
        pass
    t = frame.truth
    mouths = [f.mouth for f in perception.vision.last_faces]
    assert len(mouths) == 2
    assert min(math.dist(m, t["caregiver_mouth_px"]) for m in mouths) < 10
    # the person's face is cut by the image's edge here: its mouth is read within 25 px
    assert det is not None and math.dist((det.u, det.v), t["mouth_px"]) < 25
    assert [math.dist(f.mouth, t["caregiver_mouth_px"]) < 10 for f in perception.other_faces] == [True]


def test_the_person_lost_with_the_caregiver_in_view_pauses_and_is_never_replaced(carer_plant):
    from robobk.sim.person import Behaviour, Caregiver, HeadMotion, PersonScript, Trigger
    from robobk.vision.perception import CameraPerception

    q = np.array(load_poses()["detect"], float)
    script = PersonScript(caregiver=Caregiver(), head_motion=HeadMotion((0, 0, 0)),
                          behaviours=[Behaviour("turn_away", Trigger(at_s=0.75), duration_s=30.0)])
    carer_plant.reset(q0=q, person=script, camera=True)
    perception = CameraPerception(bowl_W=carer_plant.bowl_W, arm=carer_plant.arm)
    seen = list(_frames(carer_plant, perception, q, 16))
    before = [det for f, det in seen if f.time < 0.75]
    assert before[-1] is not None and math.dist((before[-1].u, before[-1].v), seen[0][0].truth["mouth_px"]) < 10
    after = [(f, det) for f, det in seen if f.time > 0.8]
    assert all(det is None for _, det in after)             # the caregiver never becomes the target
    carer = after[-1][0].truth["caregiver_mouth_px"]
    assert any(math.dist(o.mouth, carer) < 15 for o in perception.other_faces)
    assert perception.target_alarm and "lost" in perception.target_alarm


class _Ctx:
    """What an action sees of the supervisor: the plant, the clock, emit."""

    def __init__(self, q):
        from types import SimpleNamespace

        self.emitted = []
        self.plant = SimpleNamespace(joint_state=lambda: SimpleNamespace(q=q), camera_frame=lambda: None,
                                     stop=lambda: None)
        self.place, self.action_name = "X4", "search_face"

    def now(self):
        return 10.0

    def emit(self, signal, **data):
        self.emitted.append((signal, data))


def test_the_search_pauses_with_the_reason_when_the_person_is_lost_beside_another_face():
    from robobk.config.scenario import default_scenario
    from robobk.feeding.actions import Meal, SearchFace

    class Lost:
        name = "stub"
        target_alarm = "the person's face is lost and 1 other face(s) in view"
        other_faces = [object()]

        def face(self, frame, q):
            return None

    poses = load_poses()
    meal = Meal(bites=1, poses=poses, scenario=default_scenario(), perception=Lost())
    act, ctx = SearchFace(meal), _Ctx(np.array(poses["detect"], float))
    act.plan(ctx)
    act.done(ctx)                                    # arrived at detect: the search runs
    act.tick(ctx)
    assert ctx.emitted == [("u10", {"reason": Lost.target_alarm})]
    assert meal.faces_lost == 1


def test_simulate_with_a_caregiver_in_view_feeds_the_person(tmp_path, capsys):
    # models/person_caregiver.yaml: the caregiver stands beside the seat, the person looks
    # away as the first search starts, so the first face the sweep meets is the caregiver's
    code = main(["simulate", "--bites", "1", "--person", "caregiver", "--json", "--quiet",
                 "--out", str(tmp_path)])
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["violations"] == [] and s["bites_delivered"] == 1   # the person's bite
    v = s["vision"]
    assert v["other_face_frames"] > 0                      # she was seen, and reported
    assert v["target_on_caregiver"] == 0 and v["faces_without_truth"] == 0
    assert v["mouth_error_px"]["median"] <= 5.0             # the target track is the person's face
