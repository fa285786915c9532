"""What the feeding actions ask of perception, and the camera's answer from pixels.

The actions call ``perception.face(frame, q)`` and ``perception.food(frame,
q)`` with the plant's latest camera frame and the joint angles the arm
reports.  :class:`CameraPerception` answers with the detectors
(:class:`~robobk.vision.pipeline.Vision`) on ``frame.image``;
``robobk.sim.perception.SimulatedPerception`` is the simulated sensor used
only when a simulation does not render (``--no-camera``).

The mouth in the base frame
    The pinhole distance from the eyes (a nominal interpupillary distance)
    is the depth of the *eyes*.  Seen from above or below, the mouth is at
    another depth; assuming an upright face (a person sitting, the face
    plane vertical and turned towards the camera), the mouth is where its
    pixel's ray meets the vertical plane through the eyes' point that faces
    the camera.  The kinematics at ``q`` and the calibrated mount give the
    camera's pose for that.

Examples
--------
>>> import numpy as np
>>> from robobk.plants import CameraFrame
>>> p = CameraPerception(bowl_W=(0.13, -0.13, 0.02))
>>> p.face(CameraFrame(0.0, np.zeros((480, 640, 3), np.uint8)), np.zeros(4)) is None
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import camera_pose
from .pipeline import Vision

__all__ = ["FaceDetection", "FoodDetection", "CameraPerception", "mouth_point", "expects_face"]


@dataclass(frozen=True)
class FaceDetection:
    """A mouth seen in the image.

    ``u, v`` pixel, ``offset_px`` from the principal point (x right, y up as in
    the seed), ``distance_m`` along the optical axis, ``position_W`` the mouth
    in the base frame (``None`` when it cannot be placed), ``mouth_open``.
    """

    u: float
    v: float
    offset_px: tuple[float, float]
    distance_m: float
    position_W: tuple[float, float, float] | None = None
    mouth_open: bool | None = None


@dataclass(frozen=True)
class FoodDetection:
    """Food seen in the bowl (``portions`` left when known, ``scoop_W`` where to scoop)."""

    portions: int | None = None
    scoop_W: tuple[float, float, float] | None = None


def mouth_point(camera, q, face, arm=None):
    """(mouth in the base frame, its depth along the optical axis) for a detected face.

    Upright-face model (see the module notes); falls back to the mouth ray at
    the eyes' depth when the face has no eye points.
    """
    X_WC = camera_pose(q, camera, arm)
    R, o = X_WC[:3, :3], X_WC[:3, 3]
    u, v = face.mouth
    d = R @ np.array([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0])
    eyes = getattr(face, "eyes", None)
    if eyes is None or face.distance_m is None:
        depth = face.distance_m
        return (None if depth is None else o + d * depth), depth
    E = o + R @ camera.ray(eyes[0], eyes[1], face.distance_m)
    n = np.array([R[0, 2], R[1, 2], 0.0])            # the optical axis, horizontal part
    if np.linalg.norm(n) < 1e-6 or abs(n @ d) < 1e-9:
        return o + d * face.distance_m, face.distance_m
    s = n @ (E - o) / (n @ d)
    return o + s * d, float(s)                       # d has unit z in the camera frame


def expects_face(camera, q, point_W, distance_range=(0.05, 1.5), margin_px: float = 40.0, arm=None) -> bool:
    """Should the camera at joints ``q`` see a face whose mouth is at ``point_W``?

    The mouth projects inside the image (``margin_px`` in from the edges) at a
    distance in ``distance_range``.
    """
    p = np.linalg.inv(camera_pose(q, camera, arm)) @ np.append(np.asarray(point_W, float), 1.0)
    if not distance_range[0] <= p[2] <= distance_range[1]:
        return False
    u, v = camera.project(p[:3])
    return bool(margin_px <= u <= camera.width - margin_px and margin_px <= v <= camera.height - margin_px)


def _horizontal(v):
    """The unit horizontal part of ``v`` (``None`` when ``v`` is vertical)."""
    h = np.array([v[0], v[1], 0.0], float)
    n = float(np.linalg.norm(h))
    return None if n < 1e-9 else h / n


class CameraPerception:
    """Face and food from pixels (the detectors, the temporal filter, the kinematics)."""

    name = "camera"

    def __init__(self, vision: Vision | None = None, bowl_W=None, arm=None, seat_W=None):
        self.vision = vision or Vision(arm=arm)
        self.arm = arm
        if bowl_W is None:
            from ..config.scenario import bowl_position
            bowl_W = bowl_position()
        self.bowl_W = np.asarray(bowl_W, float)
        self.frames_seen = 0
        self._target_rule(seat_W)

    def _target_rule(self, seat_W) -> None:
        """The person is the face in the seat (the scene's mouth point), then followed
        (:mod:`robobk.vision.target`)."""
        from .target import TargetSelector, face_shape
        if seat_W is None:
            from ..config.scenario import mouth_position
            seat_W = mouth_position()
        v = self.vision
        t = v.params.track

        def in_view(q, point_W):
            return expects_face(v.camera, q, point_W, (t.min_distance_m, t.max_distance_m),
                                v.params.target.margin_px, self.arm)

        v.target = TargetSelector(v.params.target, seat_W,
                                  lambda f, q: mouth_point(v.camera, q, f, self.arm)[0],
                                  in_view, t.lost_s, lambda f: face_shape(v.camera, f))

    @property
    def other_faces(self) -> list:
        """The faces of the last frame that are not the person's (reported, never acted on)."""
        return list(self.vision.target.others) if self.vision.target is not None else []

    @property
    def target_alarm(self):
        """Why the arm must pause: the person's face lost with another face in view (or None)."""
        return self.vision.target.alarm if self.vision.target is not None else None

    @property
    def camera(self):
        """The camera model the detections are placed with (intrinsics and mount)."""
        return self.vision.camera

    def reset(self) -> None:
        self.vision.reset()
        self.frames_seen = 0

    def moved(self) -> None:
        """The arm moved the camera (see :meth:`robobk.vision.pipeline.Vision.moved`)."""
        self.vision.moved()


    def expects_face(self, q, point_W) -> bool:
        t = self.vision.params.track
        return expects_face(self.vision.camera, q, point_W, (t.min_distance_m, t.max_distance_m),
                            arm=self.arm)

    def _count(self, frame) -> None:
        if frame is not None and getattr(frame, "image", None) is not None:
            self.frames_seen += 1

    def face(self, frame, q):
        self._count(frame)
        seen = self.vision.face(frame, q)
        if seen is None:
            return None
        cam = self.vision.camera
        p, depth = mouth_point(cam, q, seen.face, self.arm)
        if p is None:
            return None
        self._facing = _horizontal(camera_pose(q, cam, self.arm)[:3, 3] - p)
        return FaceDetection(seen.u, seen.v, seen.offset_px, float(depth),
                             tuple(float(x) for x in p), seen.mouth_open)

    def _side_scale(self, q, near_W) -> float:
        """A view's correction of the face's shape for the side it sees the face from: the face
        is taken to face where the camera was when it was last tracked (the upright-face model);
        seen ``a`` off that, the eye spacing shrinks by cos a, so the shape is scaled by it."""
        facing = getattr(self, "_facing", None)
        if facing is None:
            return 1.0
        now = _horizontal(camera_pose(q, self.vision.camera, self.arm)[:3, 3] - np.asarray(near_W, float))
        return 1.0 if now is None or facing is None else float(np.clip(now @ facing, 0.2, 1.0))

    def view(self, frame, q, near_W, radius_px: float = 80.0):
        """One view of the mouth for :class:`~robobk.vision.triangulate.MouthPlacer`:
        ``(X_WC, mouth pixel, the mouth placed from this view's eye spacing, the face's image
        quality)`` or ``None``.

        The face is the detection nearest where ``near_W`` (the mouth placed so far) projects
        at ``q``, within ``radius_px``; it is read again in the image of a camera turned to
        look straight at it (:func:`~robobk.vision.triangulate.rectifying_homography`), which
        removes the wide-angle stretch that would move the mouth landmark with the view; a
        face whose shape there is not the held target's (:func:`~robobk.vision.target.face_shape`)
        gives no view.
        """
        import cv2

        from .face import MeshFaceDetector
        from .triangulate import map_back, rectifying_homography

        self._count(frame)
        if frame is None or getattr(frame, "image", None) is None:
            return None
        cam = self.vision.camera
        seen = self.vision.predicted_pixel(q, near_W)
        if seen is None:
            return None
        faces = [f for f in self.vision.faces(frame)
                 if np.hypot(f.mouth[0] - seen[0], f.mouth[1] - seen[1]) <= radius_px]
        if not faces:
            return None
        face = min(faces, key=lambda f: np.hypot(f.mouth[0] - seen[0], f.mouth[1] - seen[1]))
        if getattr(self, "_rect_detector", None) is None:
            from dataclasses import replace
            self._rect_detector = MeshFaceDetector(replace(self.vision.params.face, track=False)) \
                if isinstance(self.vision.detector, MeshFaceDetector) else None
        uv = np.asarray(face.mouth, float)
        if self._rect_detector is not None:
            centre = uv if face.eyes is None else (uv + np.asarray(face.eyes, float)) / 2
            H = rectifying_homography(cam, centre)
            warped = cv2.warpPerspective(np.ascontiguousarray(self.vision.pixels(frame)), H,
                                         (cam.width, cam.height))
            again = [f for f in self._rect_detector.detect(warped, fx=cam.fx)
                     if np.hypot(*(map_back(H, f.mouth) - uv)) <= radius_px / 4]
            if not again:
                return None
            target = self.vision.target
            if target is not None and not target.same_shape(again[0], self._side_scale(q, near_W),
                                                            target.p.view_shape_tol):
                # not the face held from the search on (robobk.vision.target): no view
                target.shape_rejects += 1
                return None
            uv = map_back(H, again[0].mouth)
        from .quality import face_quality

        p, _ = mouth_point(cam, q, face, self.arm)
        return camera_pose(q, cam, self.arm), uv, p, face_quality(self.vision.pixels(frame), face.box)

    def food(self, frame, q):
        self._count(frame)
        det = self.vision.food(frame, q, self.bowl_W, self.vision.params.food.bowl_radius_m)
        if det is None or not det.present:
            return None
        return FoodDetection(None, det.scoop_W)
