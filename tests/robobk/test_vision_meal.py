"""The meal driven by the detectors: a camera meal, a lost face, a recording from the simulator."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from robobk.cli import main
from robobk.config.poses import load_poses
from robobk.plants.drake import DrakePlant
from robobk.sim.person import Behaviour, PersonScript, Trigger
from robobk.sim.runner import run_meal


def test_camera_meal_with_a_person_who_turns_away(tmp_path, capsys):
    """Detectors on rendered frames decide u4, u5 and food_located; the search resumes."""
    code = main(["simulate", "--bites", "2", "--person", "turn_away", "--json", "--quiet",
                 "--out", str(tmp_path)])
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["violations"] == [] and s["bites_delivered"] == 2
    trail = s["trail"]
    # the face search failed while the face was turned away (no approach to a face not there),
    # then the robot searched again and fed
    assert trail[:6] == ["X0", "X1", "X2", "X3", "X4", "X10"]
    assert "X5" in trail[6:] and trail[-1] == "X0"
    v = s["vision"]
    assert v["detector"] == "blazeface+facemesh" and v["frames"] > 0
    assert v["faces_found"] > 0 and v["faces_without_truth"] == 0 and v["food_found"] >= 2
    assert v["mouth_error_px"]["median"] <= 5.0
    assert v["distance_error_rel"]["median"] <= 0.10
    html = (tmp_path / "summary.html").read_text()
    assert 'alt="camera face' in html and 'alt="camera food' in html


def test_a_face_lost_during_the_approach_stops_and_pauses():
    turn = Behaviour(do="turn_away", when=Trigger(place="X5", visit=1, after_s=0.1), duration_s=30.0)
    r = run_meal(bites=1, person=PersonScript(name="turns_in_approach", behaviours=[turn]),
                 camera=False, rest_s=0.5)
    s = r.summary
    assert s["faces_lost"] == 1 and s["violations"] == []
    assert s["trail"][-2:] == ["X5", "X9"] and s["bites_delivered"] == 0


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A short video from the simulated camera, with the simulator's truth beside it."""
    out = tmp_path_factory.mktemp("rec")
    poses = load_poses()
    plant = DrakePlant(q0=poses["detect"])
    path = out / "rec.mp4"
    writer = None
    truth = []
    steps = [np.radians([d1, d2, 0.0, -d2]) for d1, d2 in
             ((0, 0), (3, 0), (-3, 2), (5, -3), (0, 4), (-5, 0))]
    for k, dq in enumerate(steps):
        if k == 4:
            plant.person.facing = False                  # looks away for one frame
        plant.reset(q0=poses["detect"] + dq) if k != 4 else plant.refresh_scene()
        f = plant.camera_frame()
        if k == 4:
            plant.person.facing = True
        if writer is None:
            h, w = f.image.shape[:2]
            writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 10.0, (w, h))
        writer.write(cv2.cvtColor(f.image, cv2.COLOR_RGB2BGR))
        t = dict(f.truth)
        truth.append({k2: t[k2] for k2 in ("mouth_visible", "mouth_px", "mouth_distance_m")})
    writer.release()
    (out / "rec.mp4.truth.jsonl").write_text("".join(json.dumps(t) + "\n" for t in truth))
    return path, truth


def test_vision_live_reports_each_frame_of_a_recording_against_its_truth(recording, capsys, tmp_path):
    path, truth = recording
    annotated = tmp_path / "annotated.mp4"
    assert main(["vision", "live", "--camera", str(path), "--json", "--out", str(annotated)]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["frames"] == len(truth) == len(r["per_frame"])
    for rec, t in zip(r["per_frame"], truth):
        assert rec["truth"]["mouth_visible"] == t["mouth_visible"]
        assert bool(rec["faces"]) == t["mouth_visible"], rec
        if t["mouth_visible"]:
            assert rec["mouth_error_px"] < 10.0
    assert r["faces_found"] == sum(t["mouth_visible"] for t in truth)
    cap = cv2.VideoCapture(str(annotated))
    assert cap.isOpened() and int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == len(truth)
    cap.release()


def test_the_twin_of_a_real_arm_judges_p12_against_the_mouth_it_is_given():
    poses = load_poses()
    plant = DrakePlant(q0=poses["detect"])
    plant.set_camera(False)
    plant.advance(0.1)
    assert not [e for e in plant.events() if e.name == "safety_violation"]
    from robobk.kinematics import inverse, spoon_pitch
    from robobk.motion import trapezoid

    spoon = np.asarray(plant.spoon_W, float)
    plant.mouth_source = lambda: spoon + [0.04, 0.0, -0.02]   # a detected mouth 45 mm ahead
    plant.advance(0.1)
    assert not [e for e in plant.events() if e.name == "safety_violation"]   # the person came
    q1 = inverse(spoon + [0.035, 0.0, -0.02], float(spoon_pitch(plant.q)),
                 plant.scenario.feeding.elbow, plant.arm)
    plant.move(trapezoid(plant.q, q1, plant.arm))             # the arm towards it
    plant.advance(1.5)
    hits = [e.data["property"] for e in plant.events() if e.name == "safety_violation"]
    assert "P12" in hits
