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

Ranges (:data:`CAMERA_RANGES`, checked when the file is loaded; one message naming the key,
what was expected and what was found, exit 2 before anything moves): the image from
320 × 240 to 1920 × 1080; a horizontal field of view (``2·atan(w / 2fx)``) from 74° — a
150 mm face fills the image at the nearest distance the arm takes it to, 0.1 m — to 120°,
beyond which plumb_bob no longer models a lens; square pixels (fy / fx within 5 %); the
principal point within 10 % of the image size of its centre; the distortion coefficients
``k1, k2, p1, p2, k3`` within ±1, ±1, ±0.05, ±0.05, ±1.

Distortion: a frame from a lens with distortion is remapped to the pinhole image of the same
``K`` (:meth:`CameraModel.undistort`) before any detector reads it, and the simulated camera
renders the pinhole image and distorts it with the same coefficients
(:meth:`CameraModel.distort`), so the simulation sees what the lens would.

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
           "quat_to_matrix", "matrix_to_quat", "CAMERA_RANGES", "check_camera"]

CAMERA_FILE = MODELS_DIR / "camera.yaml"

#: what a camera file may hold (see the module notes): (low, high) each
CAMERA_RANGES = {
    "image_width": (320, 1920),
    "image_height": (240, 1080),
    "hfov_deg": (74.0, 120.0),
    "fy_over_fx": (0.95, 1.05),
    "principal_point_off_centre": (0.0, 0.10),     # of the image's width / height
    "distortion": ((-1.0, 1.0), (-1.0, 1.0), (-0.05, 0.05), (-0.05, 0.05), (-1.0, 1.0)),
}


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

    @property
    def hfov_deg(self) -> float:
        """The horizontal field of view of the pinhole image (degrees)."""
        return math.degrees(2 * math.atan(self.width / (2 * self.fx)))

    @property
    def distorted(self) -> bool:
        return any(abs(d) > 0 for d in self.dist)

    def _maps(self, which):
        """cv2.remap maps (cached): ``undistort`` reads the lens's image at each pinhole pixel,
        ``distort`` the pinhole image at each of the lens's pixels."""
        import cv2

        cache = self.__dict__.setdefault("_map_cache", {})
        if which not in cache:
            K, D, size = self.K, np.asarray(self.dist, float), (self.width, self.height)
            if which == "undistort":
                cache[which] = cv2.initUndistortRectifyMap(K, D, None, K, size, cv2.CV_32FC1)
            else:
                u, v = np.meshgrid(np.arange(self.width, dtype=np.float64),
                                   np.arange(self.height, dtype=np.float64))
                raw = np.stack([u.ravel(), v.ravel()], -1).reshape(-1, 1, 2)
                ideal = cv2.undistortPoints(raw, K, D, P=K).reshape(self.height, self.width, 2)
                cache[which] = (ideal[..., 0].astype(np.float32), ideal[..., 1].astype(np.float32))
        return cache[which]

    def undistort(self, image):
        """The pinhole image (this ``K``, no distortion) of a frame the lens took; the frame
        itself when the file has no distortion."""
        if not self.distorted or image is None:
            return image
        import cv2
        mx, my = self._maps("undistort")
        return cv2.remap(np.ascontiguousarray(image), mx, my, cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_REPLICATE)

    def distort(self, image):
        """What the lens shows of a pinhole image (the simulated camera's render); the image
        itself when the file has no distortion.  Pixels the pinhole image does not cover (the
        corners, under barrel distortion) repeat its edge."""
        if not self.distorted or image is None:
            return image
        import cv2
        mx, my = self._maps("distort")
        return cv2.remap(np.ascontiguousarray(image), mx, my, cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_REPLICATE)


def check_camera(cam: CameraModel, path, where=lambda key: f"key {key!r}") -> None:
    """Refuse a camera outside :data:`CAMERA_RANGES` (:class:`DataFileError`, one message)."""
    r = CAMERA_RANGES

    def refuse(key, expected, found):
        raise DataFileError(path, where(key), expected, found)

    for key, n in (("image_width", cam.width), ("image_height", cam.height)):
        lo, hi = r[key]
        if not lo <= n <= hi:
            refuse(key, f"{lo}..{hi} px", str(n))
    lo, hi = r["hfov_deg"]
    if not lo <= cam.hfov_deg <= hi:
        refuse("camera_matrix", f"a horizontal field of view {lo:g}..{hi:g} deg (2·atan(width / "
               f"2·fx); a 150 mm face fills {lo:g} deg at 0.1 m)",
               f"{cam.hfov_deg:.1f} deg (fx = {cam.fx:g} px, width {cam.width})")
    lo, hi = r["fy_over_fx"]
    if not lo <= cam.fy / cam.fx <= hi:
        refuse("camera_matrix", f"square pixels: fy / fx within {lo:g}..{hi:g}",
               f"fx = {cam.fx:g}, fy = {cam.fy:g}")
    off = r["principal_point_off_centre"][1]
    if (abs(cam.cx - (cam.width - 1) / 2) > off * cam.width
            or abs(cam.cy - (cam.height - 1) / 2) > off * cam.height):
        refuse("camera_matrix", f"the principal point within {off:.0%} of the image size of its "
               f"centre ({(cam.width - 1) / 2:g}, {(cam.height - 1) / 2:g})",
               f"({cam.cx:g}, {cam.cy:g})")
    dist = tuple(cam.dist) + (0.0,) * max(0, 5 - len(cam.dist))
    if len(cam.dist) > 5:
        refuse("distortion_coefficients", "plumb_bob: 5 coefficients k1, k2, p1, p2, k3",
               f"{len(cam.dist)} coefficients")
    for name, d, (lo, hi) in zip(("k1", "k2", "p1", "p2", "k3"), dist, r["distortion"]):
        if not lo <= d <= hi:
            refuse("distortion_coefficients", f"{name} within {lo:g}..{hi:g}", f"{d:g}")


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
    cam = CameraModel(w, h, float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]), dist, X,
                      str(doc.get("camera_name", "arm_camera")))
    check_camera(cam, path, at)
    return cam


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
