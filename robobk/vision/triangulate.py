"""The mouth placed from the arm's own motion: triangulation over views, fused with the eyes' cue.

The camera rides on the forearm and the kinematics know every pose it takes: a pixel seen at
joints ``q`` is a ray from the camera's centre (:func:`robobk.vision.camera.camera_pose`: the
DH chain at the *reported* joints and the calibrated mount) through the pixel (the calibrated
intrinsics).  Rays of the same point from two or more poses meet at the point:
:func:`triangulate` is the least-squares point nearest every ray, and
:func:`triangulation_covariance` its covariance for a pixel noise ``sigma_px`` (the pixels'
first-order effect on the solution).  A view set whose geometry is poor cannot place the
point well and is refused (:func:`geometry`: the longest baseline between the camera centres
and the widest angle between the rays).

The monocular cue — the pinhole distance from the eye spacing, a nominal interpupillary
distance — is an estimate of its own (:func:`mono_estimate`): precise across the ray, uncertain
along it by how far the person's eye spacing may be from the one assumed.  :func:`fuse` combines estimates by their
covariances (information form); :func:`agree` is the gate that refuses two cues that disagree
beyond their joint uncertainty (a false face, a head that moved between the views).

A wide-angle camera stretches a face seen off the image centre, and the face mesh's mouth then
moves by about half a pixel per degree of the camera's turn, which is most of the parallax a
turn of joint 1 gives: :func:`rectifying_homography` turns a virtual camera about the optical
centre to look straight at the face (``K R K⁻¹``), the detector reads that image, and the
landmarks are mapped back (:func:`map_back`).

Examples
--------
A point seen from two camera poses 40 mm apart is recovered exactly:

>>> import numpy as np
>>> from robobk.vision.camera import CameraModel
>>> cam = CameraModel(640, 480, 320.0, 320.0, 319.5, 239.5)
>>> X1, X2 = np.eye(4), np.eye(4)
>>> X2[:3, 3] = [0.04, 0.0, 0.0]
>>> p = np.array([0.01, -0.02, 0.17])
>>> px = [project_W(cam, X, p) for X in (X1, X2)]
>>> o, d = zip(*(ray_W(cam, X, uv) for X, uv in zip((X1, X2), px)))
>>> np.round(triangulate(o, d), 6).tolist()
[0.01, -0.02, 0.17]
>>> b, angle = geometry(o, d)
>>> round(b, 3), round(angle, 1)
(0.04, 13.3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
from pydantic import Field

__all__ = ["PlacementParams", "Placement", "MouthPlacer", "ray_W", "project_W", "triangulate",
           "triangulation_covariance", "geometry", "reprojection_px", "mono_estimate", "fuse",
           "agree", "sigma_along", "rectifying_homography", "map_back", "Z99"]

#: the normal distribution's two-sided 99 % point (a 1-D error within Z99·σ 99 % of the time)
Z99 = 2.5758


@dataclass(frozen=True)
class PlacementParams:
    """How the mouth is placed from several views (``models/supervisor.yaml``,
    ``feeding.placement``); the noise figures are measured by ``make bench`` (vision)."""

    parallax_deg: Annotated[float, Field(gt=0, le=30.0)] = 15.0      # J1 turned ± this for the views
    sigma_px: Annotated[float, Field(gt=0, le=20.0)] = 2.5            # a view's landmark noise (px)
    eye_spacing_rel_sigma: Annotated[float, Field(gt=0, le=0.5)] = 0.02   # the eyes' cue, along the ray
    min_views: Annotated[int, Field(ge=2, le=20)] = 3
    min_baseline_m: Annotated[float, Field(gt=0, le=0.5)] = 0.03
    min_angle_deg: Annotated[float, Field(gt=0, le=90.0)] = 8.0
    max_residual_px: Annotated[float, Field(gt=0, le=50.0)] = 8.0
    gate_sigma: Annotated[float, Field(gt=0, le=10.0)] = 3.0
    retries: Annotated[int, Field(ge=0, le=5)] = 1                   # view sets again after a refusal
    min_face_contrast: Annotated[float, Field(gt=0, le=100.0)] = 12.0  # grey levels (vision.quality)
    min_face_snr: Annotated[float, Field(gt=0, le=50.0)] = 3.0         # contrast / noise
    deep_cap_sigma: Annotated[float, Field(ge=0, le=5.0)] = 0.0        # fused: at most this many
                                                                       # σ of the views beyond them


def ray_W(camera, X_WC, uv):
    """(origin, unit direction) in the base frame of the ray through pixel ``uv``."""
    X_WC = np.asarray(X_WC, float)
    d = X_WC[:3, :3] @ np.array([(uv[0] - camera.cx) / camera.fx, (uv[1] - camera.cy) / camera.fy, 1.0])
    return X_WC[:3, 3].copy(), d / np.linalg.norm(d)


def project_W(camera, X_WC, p_W):
    """The pixel (u, v) of a base-frame point seen from camera pose ``X_WC``."""
    p = np.linalg.inv(np.asarray(X_WC, float)) @ np.append(np.asarray(p_W, float), 1.0)
    return np.array([camera.fx * p[0] / p[2] + camera.cx, camera.fy * p[1] / p[2] + camera.cy])


def triangulate(origins, directions) -> np.ndarray:
    """The point nearest (least squares) to every ray; ``ValueError`` when they are parallel."""
    A, b = np.zeros((3, 3)), np.zeros(3)
    for o, d in zip(origins, directions):
        d = np.asarray(d, float) / np.linalg.norm(d)
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ np.asarray(o, float)
    if len(origins) < 2 or np.linalg.cond(A) > 1e12:
        raise ValueError("the rays are parallel: no baseline")
    return np.linalg.solve(A, b)


def triangulation_covariance(camera, poses, pixels, sigma_px: float, h: float = 1e-3) -> np.ndarray:
    """Covariance (m²) of :func:`triangulate` for independent pixel noise ``sigma_px`` on every
    coordinate (first order: the numerical Jacobian of the solution in the pixels).

    >>> import numpy as np
    >>> from robobk.vision.camera import CameraModel
    >>> cam = CameraModel(640, 480, 320.0, 320.0, 319.5, 239.5)
    >>> X2 = np.eye(4); X2[0, 3] = 0.04
    >>> p = np.array([0.0, 0.0, 0.17])
    >>> C = triangulation_covariance(cam, [np.eye(4), X2], [project_W(cam, X, p) for X in (np.eye(4), X2)], 1.0)
    >>> round(1000 * float(np.sqrt(C[2, 2])), 1)     # z² σ / (f b) · √2 / √2: mm for 1 px
    3.2
    """
    pixels = [np.asarray(p, float) for p in pixels]

    def solve(pxs):
        o, d = zip(*(ray_W(camera, X, uv) for X, uv in zip(poses, pxs)))
        return triangulate(o, d)

    J = np.empty((3, 2 * len(pixels)))
    for i in range(len(pixels)):
        for k in range(2):
            hi = [p.copy() for p in pixels]
            lo = [p.copy() for p in pixels]
            hi[i][k] += h
            lo[i][k] -= h
            J[:, 2 * i + k] = (solve(hi) - solve(lo)) / (2 * h)
    return sigma_px ** 2 * J @ J.T


def geometry(origins, directions) -> tuple[float, float]:
    """(longest baseline between the camera centres (m), widest angle between the rays (°))."""
    o = [np.asarray(x, float) for x in origins]
    d = [np.asarray(x, float) / np.linalg.norm(x) for x in directions]
    base = max((float(np.linalg.norm(a - b)) for i, a in enumerate(o) for b in o[i + 1:]), default=0.0)
    ang = max((math.degrees(math.acos(float(np.clip(a @ b, -1.0, 1.0))))
               for i, a in enumerate(d) for b in d[i + 1:]), default=0.0)
    return base, ang


def reprojection_px(camera, poses, pixels, p_W) -> np.ndarray:
    """Each view's distance (px) between its pixel and the point's projection."""
    return np.array([float(np.linalg.norm(project_W(camera, X, p_W) - np.asarray(uv, float)))
                     for X, uv in zip(poses, pixels)])


def mono_estimate(camera, X_WC, p_W, rel_sigma: float, sigma_px: float):
    """(point, covariance) of a monocular placement ``p_W`` seen from ``X_WC``: known to
    ``rel_sigma`` of its range along the ray (the eye spacing's spread) and to ``sigma_px``
    across it."""
    o = np.asarray(X_WC, float)[:3, 3]
    p = np.asarray(p_W, float)
    rng = float(np.linalg.norm(p - o))
    d = (p - o) / rng
    across = sigma_px * rng / camera.fx
    along = rel_sigma * rng
    a = np.cross(d, [0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.cross(d, [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(d, a)
    C = along ** 2 * np.outer(d, d) + across ** 2 * (np.outer(a, a) + np.outer(b, b))
    return p, C


def fuse(estimates):
    """(point, covariance) of independent estimates ``[(point, covariance), ...]`` combined by
    their information (inverse covariances).

    >>> import numpy as np
    >>> x, C = fuse([(np.zeros(3), np.eye(3)), (np.ones(3), np.eye(3))])
    >>> x.tolist(), np.diag(C).tolist()
    ([0.5, 0.5, 0.5], [0.5, 0.5, 0.5])
    """
    info = sum(np.linalg.inv(C) for _, C in estimates)
    C = np.linalg.inv(info)
    x = C @ sum(np.linalg.inv(Ci) @ np.asarray(xi, float) for xi, Ci in estimates)
    return x, C


def agree(a, b, gate_sigma: float, direction=None) -> tuple[bool, float]:
    """Do two estimates ``(point, covariance)`` agree within ``gate_sigma``?  Mahalanobis in
    3-D, or along ``direction`` only (the depth: the cues' lateral errors are the pixels')."""
    e = np.asarray(a[0], float) - np.asarray(b[0], float)
    if direction is not None:
        s = math.hypot(sigma_along(a[1], direction), sigma_along(b[1], direction))
        m = abs(float(e @ (np.asarray(direction, float) / np.linalg.norm(direction)))) / max(s, 1e-12)
    else:
        m = float(math.sqrt(max(0.0, e @ np.linalg.solve(a[1] + b[1], e))))
    return m <= gate_sigma, m


def sigma_along(C, direction) -> float:
    """The standard deviation (m) of a covariance ``C`` along ``direction``."""
    u = np.asarray(direction, float)
    u = u / np.linalg.norm(u)
    return float(math.sqrt(max(0.0, u @ C @ u)))


def rectifying_homography(camera, uv) -> np.ndarray:
    """``H`` = K R K⁻¹: the image a camera turned about its centre to look through pixel ``uv``
    would see (``cv2.warpPerspective(image, H, size)``); :func:`map_back` undoes it."""
    K = camera.K
    z = np.linalg.solve(K, np.array([uv[0], uv[1], 1.0]))
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return K @ np.stack([x, y, z]) @ np.linalg.inv(K)


def map_back(H, uv) -> np.ndarray:
    """A pixel of the rectified image back in the camera's own image."""
    p = np.linalg.solve(H, np.array([uv[0], uv[1], 1.0]))
    return p[:2] / p[2]


@dataclass
class Placement:
    """The outcome of placing the mouth from a view set: ``point`` (base frame) and its
    covariance ``cov`` when placed, else ``None`` and ``reason`` says why."""

    point: np.ndarray | None
    cov: np.ndarray | None
    reason: str = ""
    views: int = 0
    baseline_m: float = 0.0
    angle_deg: float = 0.0
    residual_px: float | None = None
    triangulated: np.ndarray | None = None
    mono: np.ndarray | None = None
    mahalanobis: float | None = None
    sigma_mm: float | None = None          # along the approach
    capped_mm: float = 0.0                 # how far the deep cap drew the fused mouth back

    @property
    def ok(self) -> bool:
        return self.point is not None

    def to_dict(self) -> dict:
        r = lambda v, n=4: None if v is None else [round(float(x), n) for x in v]  # noqa: E731
        return {"ok": self.ok, "reason": self.reason, "views": self.views,
                "baseline_mm": round(1000 * self.baseline_m, 1), "angle_deg": round(self.angle_deg, 1),
                "residual_px": None if self.residual_px is None else round(self.residual_px, 2),
                "point": r(self.point), "triangulated": r(self.triangulated), "mono": r(self.mono),
                "mahalanobis": None if self.mahalanobis is None else round(self.mahalanobis, 2),
                "sigma_mm": None if self.sigma_mm is None else round(self.sigma_mm, 2),
                "capped_mm": round(self.capped_mm, 2)}


@dataclass
class MouthPlacer:
    """Collects views (camera pose, mouth pixel, the mouth placed from that view's eye
    spacing) and places the mouth: triangulated over the views, fused with the first
    (centred) view's eye-spacing cue.

    :meth:`place` refuses (``Placement.ok`` false, with the reason) a set with fewer than
    ``min_views`` views, a baseline or a ray angle below the minimum, a view whose pixel lies
    more than ``max_residual_px`` from the triangulated mouth's projection (the head moved, a
    different face), a view whose face image is too poor (contrast under ``min_face_contrast``
    or contrast / noise under ``min_face_snr``: too dark, backlit), cues that disagree (:func:`agree`), or a predicted 99 % error along the
    approach beyond ``bound_m``.  The fused mouth is drawn back to at most ``deep_cap_sigma``
    of the triangulation's σ beyond the triangulated mouth (the deep side, away from the spoon,
    is ``-direction``).
    """

    camera: object
    params: PlacementParams = field(default_factory=PlacementParams)
    views: list = field(default_factory=list)     # (X_WC, mouth uv, (mono point, cov) or None)
    quality: list = field(default_factory=list)   # each view's face (contrast, noise) or None

    def add(self, X_WC, mouth_uv, mono_W=None, quality=None) -> None:
        """One view: the camera pose, the mouth's pixel, the mouth placed from this view's eye
        spacing alone (``None``: not placed), the face's image quality
        (:func:`robobk.vision.quality.face_quality`; ``None``: not measured)."""
        self.quality.append(None if quality is None else tuple(float(x) for x in quality))
        X_WC = np.asarray(X_WC, float)
        mono = None
        if mono_W is not None:
            mono = mono_estimate(self.camera, X_WC, mono_W, self.params.eye_spacing_rel_sigma,
                                 self.params.sigma_px)
        self.views.append((X_WC, np.asarray(mouth_uv, float), mono))

    def place(self, direction, bound_m: float) -> Placement:
        p, cam = self.params, self.camera
        n = len(self.views)
        for q in self.quality:
            if q is not None and (q[0] < p.min_face_contrast
                                  or q[0] < p.min_face_snr * max(q[1], 1e-9)):
                return Placement(None, None, (
                    f"the image is too poor: the face's contrast {q[0]:.1f} grey levels (at "
                    f"least {p.min_face_contrast:g}), contrast / noise {q[0] / max(q[1], 1e-9):.1f}"
                    f" (at least {p.min_face_snr:g}): too dark, or a light behind the person"), n)
        if n < p.min_views:
            return Placement(None, None, f"{n} good view(s) of the face, {p.min_views} needed", n)
        poses = [v[0] for v in self.views]
        pixels = [v[1] for v in self.views]
        o, d = zip(*(ray_W(cam, X, uv) for X, uv in zip(poses, pixels)))
        base, ang = geometry(o, d)
        out = Placement(None, None, "", n, base, ang)
        if base < p.min_baseline_m or ang < p.min_angle_deg:
            out.reason = (f"poor geometry: baseline {1000 * base:.1f} mm (at least "
                          f"{1000 * p.min_baseline_m:g}), ray angle {ang:.1f}° (at least {p.min_angle_deg:g})")
            return out
        tri = triangulate(o, d)
        res = reprojection_px(cam, poses, pixels, tri)
        out.triangulated, out.residual_px = tri, float(res.max())
        if out.residual_px > p.max_residual_px:
            out.reason = (f"the views disagree: a mouth pixel {out.residual_px:.1f} px from the "
                          f"triangulated mouth's projection (at most {p.max_residual_px:g})")
            return out
        est = [(tri, triangulation_covariance(cam, poses, pixels, p.sigma_px))]
        mono = self.views[0][2]
        if mono is not None:
            ok, m = agree(est[0], mono, p.gate_sigma, direction)
            out.mono, out.mahalanobis = mono[0], m
            if not ok:
                gap = abs(float((tri - mono[0]) @ np.asarray(direction, float))) \
                    / float(np.linalg.norm(direction))
                out.reason = (f"the cues disagree: triangulated and eye-spacing mouths "
                              f"{1000 * gap:.1f} mm apart along the approach "
                              f"({m:.1f} σ, at most {p.gate_sigma:g})")
                return out
            est.append(mono)
        x, C = fuse(est)
        # the deep cap: the fused mouth no farther beyond the spoon's side than deep_cap_sigma
        # of the triangulation's σ past the triangulated mouth.  The eyes' cue assumes a face
        # turned to the camera and an eye spacing; a head turned away foreshortens the spacing
        # and puts that cue deep (the dangerous side), where the views assume nothing.
        u = np.asarray(direction, float) / float(np.linalg.norm(direction))
        beyond = float((tri - x) @ u)                     # > 0: x lies past tri (deeper)
        limit = p.deep_cap_sigma * sigma_along(est[0][1], u)
        if beyond > limit:
            x = x + (beyond - limit) * u
            out.capped_mm = 1000 * (beyond - limit)
        out.sigma_mm = 1000 * sigma_along(C, direction)
        if Z99 * out.sigma_mm > 1000 * bound_m:
            out.reason = (f"the predicted 99 % placement error {Z99 * out.sigma_mm:.1f} mm exceeds "
                          f"feeding.placement_error_mm ({1000 * bound_m:g})")
            return out
        out.point, out.cov = x, C
        return out
