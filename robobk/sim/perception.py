"""The simulated sensor: perception from the simulator's knowledge, for runs that do not render.

A simulation run with ``--no-camera`` renders no image, so no detector can
run; this stand-in answers the actions' two questions from what the
simulator projected into the (unrendered) camera: the mouth's pixel and
depth when the face is in view, food when portions are left.  With the
camera on (the default) the actions use
:class:`robobk.vision.perception.CameraPerception`, the detectors on pixels,
and nothing here is consulted.  On hardware there is no truth: this finds
nothing.

Examples
--------
>>> from robobk.plants import CameraFrame
>>> f = CameraFrame(0.0, None, {"mouth_visible": True, "mouth_px": (330.0, 250.0),
...                            "mouth_distance_m": 0.3, "mouth_W": (0.25, 0.0, 0.3)})
>>> locate_face(f).offset_px
(10.5, -10.5)
>>> locate_face(CameraFrame(0.0)) is None
True
"""

from __future__ import annotations

from ..vision.perception import FaceDetection, FoodDetection

__all__ = ["FaceDetection", "FoodDetection", "locate_face", "locate_food", "SimulatedPerception"]


def locate_face(frame, truth=None, image_size=None, principal=None) -> FaceDetection | None:
    """The mouth in ``frame`` or ``None`` (no frame, no face, out of view).

    Offsets are from ``principal`` (default: the centre of ``image_size``, else that of
    ``models/camera.yaml``'s 640 × 480 image, (319.5, 239.5)).
    """
    if principal is None:
        principal = (319.5, 239.5) if image_size is None else (image_size[0] / 2, image_size[1] / 2)
    if frame is None:
        return None
    truth = frame.truth if truth is None else truth
    if not truth or not truth.get("mouth_visible"):
        return None
    u, v = truth["mouth_px"]
    off = (float(u - principal[0]), float(principal[1] - v))
    pos = truth.get("mouth_W")
    return FaceDetection(float(u), float(v), off, float(truth.get("mouth_distance_m", 0.0)),
                         None if pos is None else tuple(float(x) for x in pos),
                         truth.get("mouth_open"))


def locate_food(frame, truth=None) -> FoodDetection | None:
    """Food in the bowl in ``frame`` or ``None``."""
    if frame is None:
        return None
    truth = frame.truth if truth is None else truth
    if not truth or not truth.get("bowl_visible", True):
        return None
    n = truth.get("portions")
    if n is None or n <= 0:
        return None
    return FoodDetection(int(n))


class SimulatedPerception:
    """The simulated sensor behind the actions' interface (``face(frame, q)``, ``food(frame, q)``)."""

    name = "simulated"

    def __init__(self, camera=None):
        if camera is None:
            from ..vision.camera import load_camera
            camera = load_camera()
        self.camera = camera
        self.principal = (camera.cx, camera.cy)

    def reset(self) -> None:
        pass

    def expects_face(self, q, point_W) -> bool:
        from ..vision.perception import expects_face
        return expects_face(self.camera, q, point_W)

    def spoon_loaded(self, frame):
        """The simulator knows whether the scoop took food (a camera on the forearm does not)."""
        return None if frame is None else frame.truth.get("spoon_loaded")

    def mouth_open_ratio(self, frame):
        """The simulator knows how open the mouth is (the chosen sensor, never a fallback)."""
        r = None if frame is None else (frame.truth or {}).get("mouth_open_ratio")
        return None if r is None else float(r)

    def face(self, frame, q):
        return locate_face(frame, principal=self.principal)

    def food(self, frame, q):
        return locate_food(frame)
