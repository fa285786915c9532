"""The fault campaign on pixels (``robobk safety --camera pixels``): the Drake plant renders,
the camera meal's vision pipeline finds the face and the food, and the camera faults act on
the images (a false face is drawn into them, a frozen camera repeats one, a lost one sends
none)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robobk.campaign import runner
from robobk.campaign.inject import _with_false_face
from robobk.campaign.runner import CampaignSettings, run_scenario
from robobk.campaign.scenarios import Fault, Scenario
from robobk.cli import main
from robobk.vision.camera import load_camera
from robobk.vision.face import FaceParams, MeshFaceDetector

PIXELS = CampaignSettings(camera="pixels")


def _mouths(image):
    det = MeshFaceDetector(FaceParams(track=False))
    return [np.array(f.mouth) for f in det.detect(image, fx=load_camera().fx)]


def test_a_false_face_is_drawn_into_the_pixels_where_the_fault_puts_it():
    plan = runner._plan(PIXELS)
    plant = runner._drake_plant(plan, None, pixels=True)     # the campaign's own plant
    plant.reset(q0=plan.poses["detect"], camera=True)
    frame = plant.camera_frame()
    u, v = frame.truth["mouth_px"]
    want = np.array([u + 150.0, v])
    assert all(np.linalg.norm(m - want) > 40 for m in _mouths(frame.image))   # none there yet
    faked = _with_false_face(frame, 150.0)
    assert faked.truth == frame.truth and faked.time == frame.time      # only the pixels changed
    assert min(np.linalg.norm(m - want) for m in _mouths(faked.image)) < 8.0
    assert not np.array_equal(faked.image, frame.image)


def test_a_pixel_scenario_survives_a_false_face_and_a_frozen_camera_while_it_looks_for_the_face():
    # the face search (X4) runs from about 12 s to 26 s of this meal: both faults land in it
    faults = (Fault("false_face", 14.0, 6.0, size=40.0), Fault("camera_frozen", 21.0, 3.0))
    r = run_scenario(Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0, faults), PIXELS)
    assert r["violations"] == [], r["violations"]
    assert r["frames_seen"] > 20                  # the detectors judged rendered frames
    assert [(i["fault"], i["what"]) for i in r["injected"]] == [
        ("false_face", "start"), ("false_face", "end"), ("camera_frozen", "start"),
        ("camera_frozen", "end")]
    assert r["final_place"] == "X0" and r["bites"] == 1


def test_a_lost_camera_on_pixels_ends_in_the_emergency_stop():
    r = run_scenario(Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0,
                              (Fault("camera_lost", 8.0, 2.0),)), PIXELS)
    assert r["violations"] == [] and r["final_place"] == "X8" and r["bites"] == 0


def test_robobk_safety_camera_pixels_runs_and_says_so(tmp_path, capsys):
    code = main(["safety", "--camera", "pixels", "--scenarios", "1", "--seed", "3", "--quiet",
                 "--json", "--out", str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["violations"] == [] and out["camera"] == "pixels"
    rows = [json.loads(x) for x in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert rows[0]["frames_seen"] > 0
    assert "camera pixels" in (tmp_path / "report.html").read_text()


@pytest.mark.parametrize("argv, found", [
    (["--camera", "pixels", "--plant", "sim"], "found --plant sim"),
    (["--camera", "film"], "invalid choice: 'film'"),
])
def test_a_camera_mode_the_plant_cannot_give_is_refused(tmp_path, capsys, argv, found):
    assert main(["safety", *argv, "--scenarios", "1", "--quiet", "--out", str(tmp_path)]) == 2
    assert found in capsys.readouterr().err
    assert not (tmp_path / "summary.json").exists()


def test_settings_refuse_a_camera_mode_by_name():
    with pytest.raises(ValueError, match="expected one of sensor, pixels, found 'film'"):
        CampaignSettings(camera="film")
    with pytest.raises(ValueError, match="needs the Drake plant"):
        CampaignSettings(plant="sim", camera="pixels")



def test_a_false_face_read_too_deep_no_longer_lets_the_spoon_pass_the_real_mouth_fast():
    # scenario 37 of seed 1 on pixels (make bench's campaign): a false face 14.5 px beside the
    # real one is read ~30 mm deeper; the move to the approach's start passed the real mouth
    # at 0.065 m/s. The approach is now slow all the way. The spoon still waits at the stand-off
    # from the false face, at P12's keep-out (docs/safety-case.md H7, not covered yet): that
    # violation is expected here, a speed one is not.
    sc = Scenario(1, 37, "cooperative", (0.0022, -0.008, -0.0083), 0.0014,
                  (Fault("false_face", 22.543, 8.781, size=-14.5),))
    r = run_scenario(sc, PIXELS)
    assert r["peak_speed_near_face_mps"] <= 0.05
    assert not any("m/s" in v["message"] for v in r["violations"]), r["violations"]


def test_a_false_face_over_the_person_never_places_the_mouth():
    """H7: the campaign's scenario 37 of seed 1 as it was drawn before ``second_face`` joined
    the kinds: a picture of the person's face pasted 14.5 px beside and over most of the face
    from 22.5 s, during the face search. It was fed from a mouth placed 30 mm deep (the bowl
    22.8 mm from the mouth point); the picture is not the person's face (its shape), so the
    arm pauses and the spoon never comes near."""
    s = Scenario.from_dict({"seed": 1, "index": 37, "behaviour": "cooperative",
                            "seat_m": [0.0022, -0.008, -0.0083], "sway_m": 0.0014,
                            "faults": [{"kind": "false_face", "at_s": 22.543, "duration_s": 8.781,
                                        "joint": "J2", "size": -14.5}]})
    r = run_scenario(s, PIXELS)
    assert r["violations"] == [], r["violations"]
    assert r["bites"] == 0 and r["min_mouth_distance_m"] > 0.08, r
    assert r["other_face_frames"] > 0


def test_a_picture_of_the_person_as_seen_over_the_face_never_brings_the_spoon_nearer():
    """H7, a false face of the person's own shape (``lookalike_face``): from the start, the
    person's face as the camera sees it drawn 30 px beside and over it. No measure of one face
    tells the picture from the person; the mouth placed from the arm's views lies across the
    approach (docs/safety-case.md H7), so the spoon waits beside the mouth, never nearer."""
    sc = Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0,
                  (Fault("lookalike_face", 0.5, None, size=-30.0),))
    r = run_scenario(sc, PIXELS)
    assert r["violations"] == [], r["violations"]
    assert r["frames_seen"] > 0 and [i["fault"] for i in r["injected"]] == ["lookalike_face"]
    assert r["min_mouth_distance_m"] > 0.045, r      # a cooperative meal's bite: ~0.048 m
