"""The campaign's fault ``head_turn``: the person's head turns, the face still in view; the
rendered face turns with it and the mouth point the safety monitor judges moves too."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.campaign.inject import person_script
from robobk.campaign.scenarios import Fault, Scenario, draw_scenario, fault_kinds_for
from robobk.sim.person import Behaviour, HeadMotion, PersonScript, PersonState, Trigger


def test_head_turn_is_drawn_on_pixels_with_its_yaw_either_way():
    assert "head_turn" in fault_kinds_for("drake", "pixels") and "head_turn" not in fault_kinds_for("drake")
    drawn = [f for i in range(400) for f in draw_scenario(3, i, "drake", "pixels").faults
             if f.kind == "head_turn"]
    assert drawn and {f.size > 0 for f in drawn} == {True, False}
    assert all(10.0 <= abs(f.size) <= 45.0 for f in drawn)
    s = Scenario(1, 0, "cooperative", (0.0, 0.0, 0.0), 0.0, (Fault("head_turn", 5.0, 2.0, size=30.0),))
    b = [b for b in person_script(s, [1.0] * 4).behaviours if b.do == "turn_head"]
    assert len(b) == 1 and b[0].yaw_deg == 30.0 and b[0].duration_s == 2.0


def test_a_turned_head_moves_the_mouth_about_the_head_and_comes_back():
    script = PersonScript(head_motion=HeadMotion(amplitude_m=(0.0, 0.0, 0.0)), behaviours=(Behaviour("turn_head", Trigger(at_s=1.0), duration_s=2.0,
                                                yaw_deg=30.0),))
    offset = np.array([-0.09, 0.0, -0.02])
    p = PersonState(script, np.array([0.4, 0.0, 0.35]), offset)
    still = p.mouth(0.5)
    for t in np.arange(0.0, 4.0, 0.01):
        p.step(t, np.array([1.0, 1.0, 1.0]), 0.0, False)
        if abs(t - 2.0) < 1e-9:
            turned = p.mouth(t)
    head = still - offset
    assert np.linalg.norm(turned - head) == pytest.approx(np.linalg.norm(offset))
    turn = np.degrees(np.arctan2(*(turned - head)[[1, 0]]) - np.arctan2(*offset[[1, 0]]))
    assert (turn + 180.0) % 360.0 - 180.0 == pytest.approx(30.0)
    assert np.allclose(p.mouth(4.0), still, atol=1e-3) and p.face_visible
    with pytest.raises(ValueError, match="yaw_deg"):
        Behaviour("turn_head", Trigger(at_s=1.0), yaw_deg=90.0)


def test_the_rendered_face_turns_with_the_head():
    """The Drake plant draws the face turned: its mouth projects where the turned mouth is."""
    from robobk.config.poses import load_poses
    from robobk.plants.drake import DrakePlant
    from robobk.vision.camera import load_camera
    from robobk.vision.face import FaceParams, MeshFaceDetector

    q = load_poses()["detect"]
    plant = DrakePlant(q0=q)
    det = MeshFaceDetector(FaceParams(track=False))
    fx = load_camera().fx
    seen = {}
    for yaw in (0.0, 25.0):
        plant.reset(q0=q)
        if yaw:
            plant.person._turn = (-10.0, None, float(np.radians(yaw)))
        plant.refresh_scene()
        f = plant.camera_frame()
        faces = det.detect(f.image, fx=fx)
        assert faces, yaw
        seen[yaw] = (np.array(faces[0].mouth), np.array(f.truth["mouth_px"]), faces[0].box[2])
    assert np.linalg.norm(seen[25.0][1] - seen[0.0][1]) > 10.0            # the mouth moved
    assert np.linalg.norm(seen[25.0][0] - seen[25.0][1]) < 8.0             # and is seen there
    assert seen[25.0][2] < seen[0.0][2]                                   # the face, foreshortened
