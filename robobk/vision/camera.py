"""The arm camera as data: intrinsics and the hand–eye mount, in ROS ``camera_info`` YAML.

The file (``models/camera.yaml``) is what ``robobk calibrate`` writes and
what the detectors, the servoing and the Drake plant read.  It is the ROS
``camera_info`` format the seed used (``image_width``, ``image_height``,
``camera_name``, ``camera_matrix``, ``distortion_model``,
``distortion_coefficients``, ``rectification_matrix``, ``projection_matrix``;
each matrix as ``{rows, cols, data}``), plus one key ROS ignores:

``mount``
    the camera's optical frame C in the arm's DH frame 3 (the forearm, where
    the seed's ``Camera_Link`` is fixed): ``translation`` (m) and
    ``quaternion_xyzw``, as easy_handeye writes an eye-in-hand result, and
    ``parent: dh3``.  Optical frame: x right, y down, z along the view.

Examples
--------
>>> cam = load_camera()
>>> cam.width, cam.height
(640, 480)
>>> import numpy as np
>>> u, v = cam.project(np.array([0.0, 0.0, 1.0]))
>>> float(u - cam.cx), float(v - cam.cy)
(0.0, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..config.paths import MODELS_DIR
from ..errors import DataFileError

__all__ = ["CameraModel", "load_camera", "save_camera", "camera_pose", "CAMERA_FILE",
           "quat_to_matrix", "matrix_to_quat"]

CAMERA_FILE = MODELS_DIR / "camera.yaml"


def quat_to_matrix(q):
    """Rotation matrix of a unit quaternion ``(x, y, z, w)``."""
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quat(R):
    """Unit quaternion ``(x, y, z, w)`` of a rotation matrix (w ≥ 0)."""
    R = np.asarray(R, float)
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2
    y = math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2
    z = math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2
    x = math.copysign(x, R[2, 1] - R[1, 2])
    y = math.copysign(y, R[0, 2] - R[2, 0])
    z = math.copysign(z, R[1, 0] - R[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


@dataclass(frozen=True)
class CameraModel:
    """Pinhole intrinsics (plumb_bob distortion) and the mount ``X_3C`` (4×4)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    dist: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    X_3C: np.ndarray = field(default_factory=lambda: np.eye(4), compare=False, repr=False)
    name: str = "arm_camera"

    @property
    def K(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def project(self, p_C):
        """Pixel ``(u, v)`` of camera-frame points (..., 3) (no distortion)."""
        p = np.asarray(p_C, float)
        return np.stack([self.fx * p[..., 0] / p[..., 2] + self.cx,
                         self.fy * p[..., 1] / p[..., 2] + self.cy], axis=-1)

    def ray(self, u, v, z):
        """Camera-frame point at depth ``z`` (along the optical axis) seen at pixel (u, v)."""
        return np.array([(u - self.cx) / self.fx * z, (v - self.cy) / self.fy * z, z])

    def with_intrinsics(self, fx, fy, cx, cy, dist=None, width=None, height=None):
        return replace(self, fx=float(fx), fy=float(fy), cx=float(cx), cy=float(cy),
                       dist=tuple(float(d) for d in (self.dist if dist is None else dist)),
                       width=int(width or self.width), height=int(height or self.height))

    def with_mount(self, X_3C):
        return replace(self, X_3C=np.asarray(X_3C, float).copy())


def camera_pose(q, camera: CameraModel, arm=None) -> np.ndarray:
    """``X_WC``: the camera's optical frame in the arm's base frame at DH joints ``q``.

    ``A₁A₂A₃`` (the DH chain to the forearm) times the calibrated mount.
    """
    from ..kinematics import default_arm
    from ..kinematics.fk import dh_matrix

    arm = arm or default_arm()
    T = np.eye(4)
    for i in range(3):
        T = T @ dh_matrix(float(q[i]), arm.d[i], arm.a[i], arm.alpha[i])
    return T @ camera.X_3C


def _matrix(doc, key, rows, cols, file, where=None):
    m = doc.get(key)
    try:
        data = [float(x) for x in m["data"]]
        if len(data) != rows * cols:
            raise ValueError
    except (TypeError, KeyError, ValueError):
        raise DataFileError(file, where or f"key {key!r}", f"{{rows: {rows}, cols: {cols}, "
                            f"data: [{rows * cols} numbers]}}", repr(m)) from None
    return np.array(data).reshape(rows, cols)


def load_camera(path=None) -> CameraModel:
    """Read a ROS ``camera_info`` YAML (with the optional ``mount``); one message on error."""
    from ..config.schema import load_data_yaml

    path = Path(path or CAMERA_FILE)
    ydoc = load_data_yaml(path)                 # the project's bounded YAML reader
    doc = ydoc.data

    def at(key):
        w = ydoc.where((key,))
        return f"{w} (key {key!r})" if w else f"key {key!r}"

    if not isinstance(doc, dict):
        raise DataFileError(path, None, "a ROS camera_info mapping", type(doc).__name__)
    try:
        w, h = int(doc["image_width"]), int(doc["image_height"])
    except (KeyError, TypeError, ValueError):
        raise DataFileError(path, at("image_width"), "integer image_width and image_height",
                            f"{doc.get('image_width')!r}, {doc.get('image_height')!r}") from None
    K = _matrix(doc, "camera_matrix", 3, 3, path, at("camera_matrix"))
    dc = doc.get("distortion_coefficients", {"rows": 1, "cols": 5, "data": [0] * 5})
    try:
        dist = tuple(float(x) for x in dc["data"])
    except (TypeError, KeyError, ValueError):
        raise DataFileError(path, at("distortion_coefficients"), "{data: [numbers]}",
                            repr(dc)) from None
    if w <= 0 or h <= 0 or K[0, 0] <= 0 or K[1, 1] <= 0:
        raise DataFileError(path, at("camera_matrix"), "a positive image size and focal lengths",
                            f"{w}×{h}, fx={K[0, 0]}, fy={K[1, 1]}")
    X = np.eye(4)
    mount = doc.get("mount")
    if mount is not None:
        try:
            X[:3, 3] = [float(v) for v in mount["translation"]]
            X[:3, :3] = quat_to_matrix([float(v) for v in mount["quaternion_xyzw"]])
            if mount.get("parent", "dh3") != "dh3":
                raise ValueError
        except (TypeError, KeyError, ValueError):
            raise DataFileError(path, at("mount"), "{parent: dh3, translation: [x, y, z], "
                                "quaternion_xyzw: [x, y, z, w]}", repr(mount)) from None
        if not np.isfinite(X).all():
            raise DataFileError(path, at("mount"), "finite numbers (a translation in metres and "
                                "a non-zero quaternion)", repr(mount))
    if not (np.isfinite(K).all() and all(math.isfinite(d) for d in dist)):
        raise DataFileError(path, at("camera_matrix"), "finite intrinsics and distortion",
                            f"K={K.ravel().tolist()}, distortion={list(dist)}")
    return CameraModel(w, h, float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]), dist, X,
                       str(doc.get("camera_name", "arm_camera")))


def save_camera(camera: CameraModel, path, comment: str | None = None, extra: dict | None = None):
    """Write ``camera`` as ROS ``camera_info`` YAML (+ ``mount``)."""
    import yaml

    K = camera.K
    P = np.hstack([K, np.zeros((3, 1))])
    doc = {
        "image_width": int(camera.width), "image_height": int(camera.height),
        "camera_name": camera.name,
        "camera_matrix": {"rows": 3, "cols": 3, "data": [round(float(x), 6) for x in K.ravel()]},
        "distortion_model": "plumb_bob",
        "distortion_coefficients": {"rows": 1, "cols": len(camera.dist),
                                    "data": [round(float(x), 8) for x in camera.dist]},
        "rectification_matrix": {"rows": 3, "cols": 3, "data": [float(x) for x in np.eye(3).ravel()]},
        "projection_matrix": {"rows": 3, "cols": 4, "data": [round(float(x), 6) for x in P.ravel()]},
        "mount": {"parent": "dh3",
                  "translation": [round(float(x), 6) for x in camera.X_3C[:3, 3]],
                  "quaternion_xyzw": [round(float(x), 8) for x in matrix_to_quat(camera.X_3C[:3, :3])]},
    }
    if extra:
        doc.update(extra)
    text = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)
    Path(path).write_text((f"# {comment}\n" if comment else "") + text)
