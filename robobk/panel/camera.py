"""The camera view for the page: each frame as JPEG, with that frame's detections drawn.

Every frame the panel takes is numbered (``seq``); what is drawn over it is a
:class:`Detections` record stamped with the number and time of the frame the detectors
looked at.  :func:`overlay` draws a record only over *its* frame: a record of an older
frame draws nothing (the caption says "no detections for this frame"), never a stale box.

What is drawn is what the robot perceives — the detectors' output on the pixels, never
the simulator's knowledge (``frame.truth`` is not read here):

- the person's face (the face :mod:`robobk.vision.target` chose in that frame): a thick
  green box, "the person";
- every other face: an orange box, "not the person"; a face the target rule did not judge
  (the panel's own look at a ``--camera`` source): a grey box, "face";
- each mouth (a cross) and the mouth-open ratio of the person's face;
- the food region (the bowl's predicted rim, :func:`robobk.vision.food.find_food`) and
  the scoop point, when the actions looked for food in that frame.

A frame without an image (a plant that does not render) is a dark frame that says so.

Examples
--------
>>> from robobk.plants import CameraFrame
>>> jpeg = frame_jpeg(CameraFrame(0.0, None, {}), 1, None)
>>> jpeg[:2] == b"\\xff\\xd8"
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Detections", "perceived", "own_look", "overlay", "frame_jpeg", "PERSON", "OTHER",
           "UNJUDGED", "FPS"]

SIZE = (640, 480)
FPS = 15.0                      # frames the panel takes (and streams) per second, at most
PERSON = (0, 255, 0)            # RGB: the person's face
OTHER = (255, 140, 0)           # another face: not the person
UNJUDGED = (200, 200, 200)      # a face the target rule did not judge
FOOD = (0, 200, 255)


@dataclass(frozen=True)
class Detections:
    """What the detectors made of frame ``seq`` (taken at plant time ``time``)."""

    seq: int
    time: float
    faces: tuple = ()
    decided: bool = False       # the target rule judged these faces
    target: object = None       # the person's face (one of ``faces``) or None
    food: object = None         # a robobk.vision.food.FoodDetection or None


def perceived(vision, frame, seq: int) -> Detections | None:
    """The actions' vision's detections of ``frame`` as frame ``seq``'s record, or ``None``
    when vision last looked at another frame (nothing of it is drawn)."""
    looked = getattr(vision, "looked", None)
    if frame is None or looked is None or looked.time != frame.time:
        return None
    food = getattr(vision, "looked_food", None)
    food = food[1] if food is not None and food[0] == frame.time else None
    return Detections(seq, frame.time, looked.faces, looked.decided, looked.target, food)


def own_look(vision, frame, seq: int, q=None, perception=None) -> Detections | None:
    """The panel's own look at ``frame`` (one the actions' vision did not look at), with its
    own ``vision`` (a detector of the panel's: the actions' keeps its own tracking state).

    With ``perception`` (the actions' :class:`~robobk.vision.perception.CameraPerception`, on
    the same camera) and the joints ``q`` the arm reported with the frame: its target rule
    judges the faces (:meth:`~robobk.vision.target.TargetSelector.judge`, which changes
    nothing) and the food is looked for in the bowl's region
    (:func:`~robobk.vision.food.find_food`).  Without: the faces, not judged."""
    if frame is None or getattr(frame, "image", None) is None:
        return None
    faces = tuple(vision.faces(frame))
    pv = getattr(perception, "vision", None)
    if pv is None or q is None:
        return Detections(seq, frame.time, faces)
    target, decided = None, False
    if pv.target is not None:
        target, _ = pv.target.judge(faces, q)
        decided = True
    from ..vision.camera import camera_pose
    from ..vision.food import find_food

    food = find_food(vision.pixels(frame), pv.camera, camera_pose(q, pv.camera, perception.arm),
                     perception.bowl_W, pv.params.food.bowl_radius_m, pv.params.food)
    h, w = frame.image.shape[:2]
    if food.region is None or not (0 <= food.region[:, 0].mean() < w and 0 <= food.region[:, 1].mean() < h):
        food = None                               # the bowl is not in view
    return Detections(seq, frame.time, faces, decided, target, food)


def _text(img, text, org, colour, scale=0.55):
    import cv2

    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 4, cv2.LINE_AA)
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv2.LINE_AA)


def overlay(frame, seq: int, det: Detections | None) -> np.ndarray:
    """An RGB image of frame ``seq`` with ``det`` drawn — only when ``det`` is that frame's."""
    import cv2

    image = None if frame is None else getattr(frame, "image", None)
    if image is None:
        img = np.full((SIZE[1], SIZE[0], 3), 32, np.uint8)
        _text(img, "no camera image" if frame is None else "camera not rendered", (20, 40),
              (230, 230, 230), 0.9)
        return img
    img = np.ascontiguousarray(image[..., :3]).copy()
    h, w = img.shape[:2]
    cv2.drawMarker(img, (w // 2, h // 2), (200, 200, 200), cv2.MARKER_CROSS, 24, 1)
    mine = det is not None and det.seq == seq and det.time == frame.time
    caption = f"frame {seq}  t {frame.time:.2f} s"
    if not mine:
        _text(img, caption + "  no detections for this frame", (8, h - 10), (230, 230, 230))
        return img
    for f in det.faces:
        if det.decided:
            colour, label, thick = (PERSON, "the person", 3) if f is det.target else \
                (OTHER, "not the person", 2)
        else:
            colour, label, thick = UNJUDGED, "face", 2
        x, y, bw, bh = (int(round(v)) for v in f.box)
        cv2.rectangle(img, (x, y), (x + bw, y + bh), colour, thick)
        u, v = (int(round(c)) for c in f.mouth)
        cv2.drawMarker(img, (u, v), colour, cv2.MARKER_CROSS, 14, 2)
        _text(img, label, (x, max(14, y - 6)), colour)
    shown = det.target if det.decided else (det.faces[0] if det.faces else None)
    if shown is not None and getattr(shown, "mouth_ratio", None) is not None:
        _text(img, f"mouth open {shown.mouth_ratio:.2f}", (8, h - 34),
              PERSON if shown is det.target else UNJUDGED)
    food = det.food
    if food is not None and getattr(food, "region", None) is not None:
        cv2.polylines(img, [np.round(food.region).astype(np.int32)], True, FOOD, 2)
        if food.scoop_px is not None:
            cv2.circle(img, tuple(int(round(c)) for c in food.scoop_px), 6, FOOD, 2)
        c = np.round(food.region.mean(0)).astype(int)
        _text(img, "food" if food.present else "bowl: no food", (int(c[0]) - 20, int(c[1])), FOOD)
    faces = len(det.faces)
    _text(img, caption + f"  {faces} face{'s' if faces != 1 else ''}", (8, h - 10), (230, 230, 230))
    return img


def frame_jpeg(frame, seq: int, det: Detections | None, quality: int = 80) -> bytes:
    """Frame ``seq`` (or ``None``) with its detections, encoded as JPEG."""
    import cv2

    img = overlay(frame, seq, det)
    ok, buf = cv2.imencode(".jpg", img[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:                                 # pragma: no cover - OpenCV always encodes uint8
        raise RuntimeError("JPEG encoding failed")
    return buf.tobytes()
