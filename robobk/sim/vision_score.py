"""Scoring the detectors in a simulated meal against the simulator's truth (scoring only).

:class:`ScoredPerception` wraps the perception the actions use and passes
every answer through unchanged; beside it, it compares each face and food
answer with the frame's ``truth`` (what the simulator projected) and keeps a
few annotated frames for the meal's report.  Nothing it learns flows back
into a decision.

Examples
--------
>>> class Always:
...     name = "stub"
...     def face(self, frame, q): return None
...     def food(self, frame, q): return None
>>> s = ScoredPerception(Always())
>>> s.face(None, None) is None, s.summary()["frames"]
(True, 0)
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["ScoredPerception"]


class ScoredPerception:
    """The inner perception, unchanged, with its errors against the truth recorded."""

    def __init__(self, inner, keep_frames: int = 4):
        self.inner = inner
        self.name = getattr(inner, "name", type(inner).__name__)
        self._last = {}              # question -> the last frame it was asked about
        self.faces_found = 0
        self.food_found = 0
        self.face_frames = 0
        self.mouth_err = []
        self.dist_err = []
        self.false_faces = 0
        self.on_caregiver = 0        # frames whose target face was the caregiver's (by the truth)
        self.other_face_frames = 0   # frames with a face reported besides the target
        self.keep_frames = keep_frames
        self.snapshots = []          # (label, time, BGR image)

    def __getattr__(self, name):     # expects_face, spoon_loaded, reset... of the inner one
        return getattr(self.inner, name)

    def _frame(self, frame, question):
        """A frame not yet scored for ``question`` (the actions ask again about the frame
        they already have; a frame is held, not its ``id``, which a later frame may reuse)."""
        if frame is None or self._last.get(question) is frame:
            return False
        self._last[question] = frame
        return True

    def face(self, frame, q):
        det = self.inner.face(frame, q)
        if self._frame(frame, "face"):
            self.face_frames += 1
            truth = getattr(frame, "truth", {}) or {}
            if getattr(self.inner, "other_faces", None):
                self.other_face_frames += 1
            if det is not None:
                self.faces_found += 1
                carer = truth.get("caregiver_mouth_px")
                if carer is not None and (not truth.get("mouth_visible") or truth.get("mouth_px") is None
                                          or math.dist((det.u, det.v), carer)
                                          < math.dist((det.u, det.v), truth["mouth_px"])):
                    self.on_caregiver += 1
                if truth.get("mouth_visible") and truth.get("mouth_px") is not None:
                    self.mouth_err.append(math.dist((det.u, det.v), truth["mouth_px"]))
                    d = truth.get("mouth_distance_m")
                    if d:
                        self.dist_err.append(abs(det.distance_m - d) / d)
                else:
                    self.false_faces += 1
                self._snap("face", frame)
        return det

    def food(self, frame, q):
        det = self.inner.food(frame, q)
        if self._frame(frame, "food") and det is not None:
            self.food_found += 1
            self._snap("food", frame)
        return det

    def _snap(self, label, frame):
        if frame.image is None or len(self.snapshots) >= self.keep_frames:
            return
        if sum(1 for s in self.snapshots if s[0] == label) >= self.keep_frames // 2:
            return
        vision = getattr(self.inner, "vision", None)
        if vision is None:
            return
        from ..vision.pipeline import annotate
        faces = vision.last_faces if label == "face" else []
        food = vision.last_food if label == "food" else None
        self.snapshots.append((label, frame.time, annotate(frame.image, faces, food,
                                                           text=f"{label} t={frame.time:.1f}s")))

    def summary(self) -> dict:
        def stats(xs, p95=True):
            if not xs:
                return None
            d = {"median": round(float(np.median(xs)), 3)}
            if p95:
                d["p95"] = round(float(np.percentile(xs, 95)), 3)
            return d

        vision = getattr(self.inner, "vision", None)
        return {"detector": vision.name if vision is not None else self.name,
                "frames": vision.frames if vision is not None else self.face_frames,
                "faces_found": self.faces_found, "faces_without_truth": self.false_faces,
                "mouth_error_px": stats(self.mouth_err),
                "distance_error_rel": stats(self.dist_err, p95=False),
                "food_found": self.food_found, "other_face_frames": self.other_face_frames,
                "target_on_caregiver": self.on_caregiver}
