"""Which face is the person to feed: the one in the seat, followed from the search on.

The detector returns every face in the frame.  :class:`TargetSelector` decides, frame by
frame, which one (if any) is the *target*, from pixels and the joint angles the arm reports
only:

- each face's mouth is placed in the base frame (``place(face, q)``: the pixel, the
  distance estimate, the kinematics at ``q`` and the calibrated mount);
- **before a target is held**, a face is the target when its mouth is within
  ``seat_radius_m`` of the seat's mouth point (the scene file's ``person::mouth``, where
  the person sits) — the nearest such face;
- **once held** (the temporal filter confirmed it), the target is the face in the seat
  region within ``match_m`` of where the target was last placed — the nearest; no other
  face ever becomes the target, for the rest of the meal (:meth:`reset` starts a new one);
- **the same face, not only the same place**: the held target carries its face's shape,
  :func:`face_shape` (the angle between the eyes' midpoint and the mouth over the angle
  between the eyes, seen through the calibrated camera), followed frame by frame (a moving
  mean, ``shape_follow`` of each new frame); a face whose shape differs from it by more than
  ``shape_tol`` (relative) is not the target, however near its place — a face that takes
  the person's place in the image (a picture, another person leaning in over the person)
  changes the shape at once, where the person's own face changes it slowly as the camera
  moves (the target is lost then, and with another face in view the arm pauses); a
  placement view (:meth:`robobk.vision.perception.CameraPerception.view`) compares the face
  it reads with ``view_shape_tol``; a face cut by the image border (the camera close to the
  face at the end of an approach) has no shape to compare (the mesh guesses the part it does
  not see): it is followed by its place alone and does not move the followed shape, so a
  face that took the person's place meanwhile is refused as soon as it is whole in view;
- every other face is an *other* face: reported (:attr:`others`), never acted on;
- the target is **lost** when it should be in view (its last placement projects inside the
  image, ``margin_px`` in) and has not been seen for ``lost_s``; lost while another face
  is in view raises :attr:`alarm` (a sentence) for that frame: the arm pauses (u10) and
  does not switch.

Examples
--------
>>> import numpy as np
>>> from robobk.vision.face import Face
>>> sel = TargetSelector(TargetParams(), seat_W=(0.3, 0.0, 0.3),
...                      place=lambda f, q: np.array([0.3 + f.mouth[0] / 1000, 0.0, 0.3]))
>>> person, carer = Face((0, 0, 9, 9), (0.0, 0.0), 0.9), Face((0, 0, 9, 9), (200.0, 0.0), 0.99)
>>> sel.choose([carer, person], None, 0.0)[0] is person, sel.others[0] is carer
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TargetParams", "TargetSelector", "face_shape", "whole_in_image"]


def face_shape(camera, face) -> float | None:
    """The face's shape seen through ``camera``: the angle from the eyes' midpoint to the mouth
    over the angle between the eye centres (rays through the pinhole model, so a face's place
    in the image stretches it less than pixel distances would); ``None`` without eye points,
    and ``None`` for a face cut by the image border (:func:`whole_in_image`): the mesh then
    guesses the part it does not see, and the shape it gives is not the face's (the person's
    own face, close to the camera at the end of an approach, read 6-8 % off that way)."""
    pts = getattr(face, "landmarks", None)
    if pts is None or getattr(face, "eyes", None) is None or not whole_in_image(camera, pts):
        return None
    from .face import EYE_L, EYE_R

    def ray(uv):
        d = np.array([(uv[0] - camera.cx) / camera.fx, (uv[1] - camera.cy) / camera.fy, 1.0])
        return d / np.linalg.norm(d)

    el, er = pts[list(EYE_L)].mean(0)[:2], pts[list(EYE_R)].mean(0)[:2]
    a, b = ray(el), ray(er)
    e, m = ray((el + er) / 2), ray(face.mouth)
    eyes = float(np.arccos(np.clip(a @ b, -1.0, 1.0)))
    if eyes < 1e-6:
        return None
    return float(np.arccos(np.clip(e @ m, -1.0, 1.0))) / eyes


def whole_in_image(camera, landmarks) -> bool:
    """Do all the face's landmarks (pixels) lie inside ``camera``'s image?"""
    uv = np.asarray(landmarks, float)[:, :2]
    return bool(np.all(uv >= 0.0) and np.all(uv[:, 0] <= camera.width - 1)
                and np.all(uv[:, 1] <= camera.height - 1))


@dataclass(frozen=True)
class TargetParams:
    """``models/vision.yaml``, key ``target``."""

    seat_radius_m: float = 0.08     # a face whose mouth is this near the seat's mouth point
    match_m: float = 0.06           # the held target: within this of its last placement
    margin_px: float = 40.0         # the target is expected in view this far inside the image
    shape_tol: float = 0.07         # the held target's face shape: within this (relative)
    view_shape_tol: float = 0.12    # ... in a placement view (J1 turned ±15°: the person's
                                    # own face reads up to 9 % off there, a picture 15-30 %)
    shape_follow: float = 0.3       # each new frame's share of the followed shape

    def __post_init__(self):
        for k in ("seat_radius_m", "match_m"):
            if not getattr(self, k) > 0:
                raise ValueError(f"{k} must be > 0, found {getattr(self, k)}")
        for k in ("shape_tol", "view_shape_tol"):
            if not 0.01 <= getattr(self, k) <= 0.3:
                raise ValueError(f"{k} must be within 0.01..0.3, found {getattr(self, k)}")
        if not 0.0 < self.shape_follow <= 1.0:
            raise ValueError(f"shape_follow must be within 0..1 (above 0), found {self.shape_follow}")
        if not self.margin_px >= 0:
            raise ValueError(f"margin_px must be >= 0, found {self.margin_px}")


class TargetSelector:
    """The target face among a frame's faces (see the module notes).

    ``place(face, q)`` gives a face's mouth in the base frame (or ``None``);
    ``in_view(q, point_W)`` says whether the camera at ``q`` should see a mouth at
    ``point_W`` (``None``: always); ``shape(face)`` is :func:`face_shape` through the camera
    (``None``: shapes are not compared).
    """

    def __init__(self, params: TargetParams, seat_W, place, in_view=None, lost_s: float = 0.5,
                 shape=None):
        self.p = params
        self.seat_W = np.asarray(seat_W, float)
        self.place = place
        self.in_view = in_view
        self.shape = shape
        self.lost_s = float(lost_s)
        self.reset()

    def reset(self) -> None:
        self.target_W = None        # where the held target's mouth was last placed
        self.held = False           # the temporal filter confirmed the target
        self._seen_t = None         # when the target was last seen
        self.others: list = []      # the other faces of the last frame
        self.target = None          # the target face of the last frame (or None)
        self.alarm: str | None = None
        self.other_frames = 0       # frames that showed another face
        self._target_p = None
        self.target_shape = None    # the held target's face shape (followed)
        self.shape_rejects = 0      # faces at the target's place refused for their shape

    def _placed(self, faces, q) -> list:
        out = []
        for f in faces or ():
            p = self.place(f, q)
            out.append((f, None if p is None else np.asarray(p, float)))
        return out

    def _pick(self, placed, held, target_W):
        """(the nearest face the rule takes, or None, as (distance, face, place); how many
        were refused for their shape) — ``held``/``target_W``: the state to judge by."""
        best, rejects = None, 0
        for f, p in placed:
            if p is None or not self.in_seat(p):
                continue                                # only ever a face in the seat
            if held:                                    # ... and, once held, the same face
                d = float(np.linalg.norm(p - target_W))
                if d > self.p.match_m:
                    continue
                if not self.same_shape(f):
                    rejects += 1
                    continue
            else:
                d = float(np.linalg.norm(p - self.seat_W))
            if best is None or d < best[0]:
                best = (d, f, p)
        return best, rejects

    def judge(self, faces, q):
        """``(target, others)``: the face :meth:`choose` would take in a frame of ``faces``
        at ``q``, and the rest — without following it (no state changes: for a viewer, e.g.
        the panel's camera view, from any thread)."""
        held, target_W = self.held, self.target_W
        if target_W is None:
            held = False
        best, _ = self._pick(self._placed(faces, q), held, target_W)
        target = None if best is None else best[1]
        return target, [f for f in faces or () if f is not target]

    def choose(self, faces, q, now: float) -> list:
        """The target face of this frame as a list (empty: none); sets :attr:`others`."""
        placed = self._placed(faces, q)
        best, rejects = self._pick(placed, self.held, self.target_W)
        self.shape_rejects += rejects
        self.target = None if best is None else best[1]
        self.others = [f for f, _ in placed if f is not self.target]
        if self.others:
            self.other_frames += 1
        if best is not None:
            self._seen_t = now
            self._target_p = best[2]
            if self.held:
                self.target_W = best[2]
                self._follow_shape(best[1])
            self.alarm = None
            return [best[1]]
        self.alarm = None
        if self.held and self.others and self._lost(q, now):
            self.alarm = (f"the person's face is lost and {len(self.others)} other face(s) in "
                          f"view: the arm does not switch to another face")
        return []

    def in_seat(self, point_W) -> bool:
        """Is a mouth placed at ``point_W`` in the seat region?"""
        return bool(np.linalg.norm(np.asarray(point_W, float) - self.seat_W) <= self.p.seat_radius_m)

    def confirmed(self, face) -> None:
        """The temporal filter confirmed ``face`` (this frame's target): hold it."""
        if face is not None and face is self.target and not self.held:
            self.held = True
            self.target_W = self._target_p
            self.target_shape = None if self.shape is None else self.shape(face)

    def same_shape(self, face, scale: float = 1.0, tol: float | None = None) -> bool:
        """Is ``face``'s shape (times ``scale``: a view's correction for the side it sees the
        face from) the held target's, within ``tol`` (default ``shape_tol``)? True when
        either is not known (no shapes compared, or no eye points)."""
        if self.shape is None or self.target_shape is None:
            return True
        s = self.shape(face)
        tol = self.p.shape_tol if tol is None else tol
        return s is None or abs(s * scale / self.target_shape - 1.0) <= tol

    def _follow_shape(self, face) -> None:
        if self.shape is None:
            return
        s = self.shape(face)
        if s is None:
            return
        k = self.p.shape_follow
        self.target_shape = s if self.target_shape is None else (1 - k) * self.target_shape + k * s

    def _lost(self, q, now) -> bool:
        if self._seen_t is not None and now - self._seen_t < self.lost_s:
            return False
        return self.in_view is None or bool(self.in_view(q, self.target_W))
