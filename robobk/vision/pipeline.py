"""One object the feeding actions and the commands ask: what does this frame show?

:class:`Vision` holds the camera model, the face detector, the temporal
filter and the food settings.  It answers from pixels only (``frame.image``)
and the joint angles the arm reports; ``frame.truth`` is never read here.

Examples
--------
>>> import numpy as np
>>> from robobk.plants import CameraFrame
>>> v = Vision()
>>> v.faces(CameraFrame(0.0, np.zeros((480, 640, 3), np.uint8)))
[]
>>> v.faces(CameraFrame(0.0, None))
[]
"""

from __future__ import annotations

import numpy as np

from .camera import CameraModel, camera_pose, load_camera
from .face import make_face_detector
from .food import find_food
from .params import VisionParams, load_vision_params
from .servo import pixel_offset
from .tracking import FaceTrack

__all__ = ["Vision", "annotate", "FaceSeen", "Looked"]


class Looked:
    """What vision made of one frame, stamped with the frame's time (the panel draws it only
    over that frame): every face, and — when the target rule ran on it (``decided``) — the
    person's face (``target``, or ``None``) and the others."""

    __slots__ = ("time", "faces", "decided", "target", "others")

    def __init__(self, time, faces, decided=False, target=None, others=()):
        self.time, self.faces, self.decided = time, tuple(faces), decided
        self.target, self.others = target, tuple(others)


class FaceSeen:
    """A confirmed face as the actions use it: pixel, offset from centre, distance, mouth."""

    __slots__ = ("face", "u", "v", "offset_px", "distance_m", "mouth_open", "time")

    def __init__(self, face, camera, time):
        self.face = face
        self.u, self.v = face.mouth
        self.offset_px = pixel_offset(camera, self.u, self.v)
        self.distance_m = face.distance_m
        self.mouth_open = face.mouth_open
        self.time = time


class Vision:
    """Detectors + filter on one camera (see the module notes)."""

    def __init__(self, camera: CameraModel | None = None, params: VisionParams | None = None,
                 arm=None):
        self.camera = camera or load_camera()
        self.params = params or load_vision_params()
        self.detector = make_face_detector(self.params.face)
        self.track = FaceTrack(self.params.track)
        self.arm = arm
        self.target = None          # a TargetSelector: which face is the person (None: the
                                    # most confident plausible one)
        self.frames = 0
        self.last_faces: list = []
        self.last_food = None
        self.looked: Looked | None = None       # the last frame's faces, stamped
        self.looked_food = None                 # (frame time, the food detection)
        self._last_frame = None
        self._tracked = None
        self._pixels = (None, None)     # (frame, its pinhole image)

    @property
    def name(self) -> str:
        return self.detector.name

    def reset(self) -> None:
        self.track.reset()
        self.detector.reset()
        if self.target is not None:
            self.target.reset()

    @property
    def eye_distance_m(self) -> float:
        """The distance between the eye centres the face's distance is estimated from."""
        return self.params.face.eye_distance_m

    def set_eye_distance(self, metres: float) -> None:
        """Use the person's own eye spacing from the next frame on (``FaceParams`` checks it)."""
        from dataclasses import replace

        face = replace(self.params.face, eye_distance_m=float(metres))
        self.params = replace(self.params, face=face)
        self.detector.p = face

    def moved(self) -> None:
        """The camera moved (the arm finished a move): the next frame is searched whole (the
        face mesh's crop around the last face no longer frames it) and the face may have jumped
        in the image."""
        self.detector.reset()
        self.track.moved()

    def pixels(self, frame):
        """``frame``'s image as the pinhole camera of :attr:`camera` sees it: undistorted when
        the camera file has a lens distortion (cached per frame), else the image itself."""
        if frame is None or frame.image is None:
            return None
        if self._pixels[0] is not frame:
            self._pixels = (frame, self.camera.undistort(frame.image))
        return self._pixels[1]

    def faces(self, frame, q=None):
        """Raw detections in ``frame`` (most confident first, every face); cached per frame.

        With a :attr:`target` selector and the joints ``q``, only the target's face goes on
        to the temporal filter; the others are reported (``target.others``), never tracked."""
        if frame is None or frame.image is None:
            return []
        if frame is self._last_frame:
            return self.last_faces
        self._last_frame = frame
        self.frames += 1
        self.last_faces = self.detector.detect(self.pixels(frame), fx=self.camera.fx)
        chosen = self.last_faces
        self.looked = Looked(frame.time, self.last_faces)
        if self.target is not None and q is not None:
            chosen = self.target.choose(self.last_faces, q, frame.time)
            self.looked = Looked(frame.time, self.last_faces, True,
                                 chosen[0] if chosen else None, self.target.others)
        self._tracked = self.track.update(chosen, frame.time)
        if self.target is not None and self._tracked is not None:
            self.target.confirmed(self._tracked)
        return self.last_faces

    def face(self, frame, q=None):
        """The confirmed face in ``frame`` (temporal filter; with ``q``, the target's) as
        :class:`FaceSeen`, or ``None``."""
        self.faces(frame, q)
        if frame is None or frame.image is None or self._tracked is None:
            return None
        return FaceSeen(self._tracked, self.camera, frame.time)

    def food(self, frame, q, bowl_W, radius_m):
        """Food in the bowl seen in ``frame`` with the arm at joints ``q``."""
        if frame is None or frame.image is None:
            return None
        X_WC = camera_pose(q, self.camera, self.arm)
        self.last_food = find_food(self.pixels(frame), self.camera, X_WC, bowl_W, radius_m,
                                   self.params.food)
        self.looked_food = (frame.time, self.last_food)
        return self.last_food

    def predicted_pixel(self, q, point_W):
        """Where a world point should appear at joints ``q`` (``None`` behind the camera)."""
        X_WC = camera_pose(q, self.camera, self.arm)
        p = np.linalg.inv(X_WC) @ np.append(np.asarray(point_W, float), 1.0)
        if p[2] <= 0.01:
            return None
        u, v = self.camera.project(p[:3])
        return float(u), float(v), float(p[2])


def annotate(image, faces=(), food=None, text=None):
    """A BGR copy of RGB ``image`` with face boxes, mouths, the bowl region and the scoop point."""
    import cv2

    out = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2BGR)
    for i, f in enumerate(faces):
        x, y, w, h = (int(round(v)) for v in f.box)
        colour = (0, 220, 0) if i == 0 else (0, 160, 255)
        cv2.rectangle(out, (x, y), (x + w, y + h), colour, 2)
        u, v = (int(round(c)) for c in f.mouth)
        cv2.drawMarker(out, (u, v), (0, 0, 255), cv2.MARKER_CROSS, 16, 2)
        label = f"{f.confidence:.2f}"
        if f.distance_m is not None:
            label += f" {f.distance_m:.2f} m"
        if f.mouth_open is not None:
            label += " open" if f.mouth_open else " closed"
        cv2.putText(out, label, (x, max(12, y - 6)), cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                    cv2.LINE_AA)
    if food is not None and food.region is not None:
        cv2.polylines(out, [np.round(food.region).astype(np.int32)], True, (255, 200, 0), 1)
        if food.scoop_px is not None:
            cv2.circle(out, tuple(int(round(c)) for c in food.scoop_px), 6, (255, 0, 255), 2)
    if text:
        cv2.putText(out, text, (8, out.shape[0] - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                    (255, 255, 255), 1, cv2.LINE_AA)
    return out
