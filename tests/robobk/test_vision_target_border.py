"""The person's own face, cut by the image border at the end of an approach, stays the target.

``tests/data/target/approach-border.npz``: the face detections of two approaches of
``robobk run --port sim --bites 3`` (the firmware in simavr, the twin's rendered frames), from
the last frame that shows the whole face to the frame the target rule refused: the camera close
to the face, its upper part leaves the image, the mesh guesses it and the shape read from it
drifted 6-12 % (the followed shape with it), until the person's own face was "another face"
and the third approach paused (u10).  Each approach is replayed here through the target rule
with its recorded placements (no Drake, no detector)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from robobk.vision.camera import load_camera
from robobk.vision.face import Face
from robobk.vision.params import load_vision_params
from robobk.vision.target import TargetSelector, face_shape, whole_in_image

DATA = Path(__file__).resolve().parents[1] / "data" / "target" / "approach-border.npz"
APPROACHES = (0, 1, 2)


def _approach(k):
    """The approach's frames: (time, its one face, where the face's mouth was placed)."""
    z = np.load(DATA)
    a = lambda name: z[f"a{k}_{name}"]  # noqa: E731
    return [(float(t), Face(tuple(box), tuple(m), float(c), eyes=tuple(e),
                            landmarks=np.asarray(lm, float)), np.asarray(p, float))
            for t, box, m, c, e, lm, p in zip(a("t"), a("box"), a("mouth"), a("confidence"),
                                              a("eyes"), a("landmarks"), a("placed"))]


def _held(frames, cam):
    """A target rule holding the approach's first (whole) face, with its placements."""
    placed = {id(f): p for _, f, p in frames}
    t0, f0, p0 = frames[0]
    sel = TargetSelector(load_vision_params().target, seat_W=p0,
                         place=lambda f, q: placed.get(id(f), p0), in_view=lambda q, w: True,
                         shape=lambda f: face_shape(cam, f))
    assert sel.choose([f0], None, t0) == [f0]
    sel.confirmed(f0)
    assert sel.held and sel.target_shape is not None
    return sel


def test_the_persons_face_cut_by_the_border_stays_the_target():
    cam = load_camera()
    for k in APPROACHES:
        _replay(cam, _approach(k))


def _replay(cam, frames):
    assert whole_in_image(cam, frames[0][1].landmarks)
    assert not whole_in_image(cam, frames[-1][1].landmarks)     # the frame refused in the run
    sel = _held(frames, cam)
    shape0 = sel.target_shape
    for t, f, _ in frames[1:]:
        assert sel.choose([f], None, t) == [f], (t, face_shape(cam, f), shape0)
        assert sel.alarm is None and sel.others == []
    assert sel.shape_rejects == 0
    # the cut frames did not move the followed shape: they have none
    assert sel.target_shape == pytest.approx(shape0)


def test_a_false_face_after_the_cut_is_still_refused():
    """The border changes nothing for a whole face: one 18 % off at the person's place, once
    the approach's cut frames have passed, is another face."""
    cam = load_camera()
    frames = _approach(0)
    sel = _held(frames, cam)
    for t, f, _ in frames[1:]:
        sel.choose([f], None, t)
    t0, f0, _ = frames[0]
    eyes, mouth = np.asarray(f0.eyes), np.asarray(f0.mouth)
    picture = replace(f0, mouth=tuple(eyes + 1.18 * (mouth - eyes)))
    assert whole_in_image(cam, picture.landmarks)
    assert sel.choose([picture], None, frames[-1][0] + 0.2) == []
    assert sel.others == [picture] and sel.shape_rejects == 1
