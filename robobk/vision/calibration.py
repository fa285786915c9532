"""Camera calibration: intrinsics from chessboard views, the eye-in-hand mount from arm poses.

:func:`calibrate_intrinsics` finds the board's inner corners in each image
(``cv2.findChessboardCorners`` + ``cornerSubPix``) and fits the pinhole model
with plumb_bob distortion (``cv2.calibrateCamera``).

:func:`calibrate_handeye` takes views of a board that stays put while the arm
moves: for each view the forearm's pose from the kinematics (DH frame 3, at
the joint angles the arm reported) and the board's pose in the camera
(``cv2.solvePnP`` with the intrinsics), and solves ``AX = XB`` for the
camera's mount on the forearm (``cv2.calibrateHandEye``, Tsai's method by
default).

:func:`render_board` draws a board seen by a pinhole camera at a known pose
(the homography ``K [r₁ r₂ t]`` of the board plane, exact for an undistorted
pinhole): the tests and ``robobk calibrate`` round trips use it to check that
known intrinsics and a known mount are recovered.

Examples
--------
>>> import numpy as np
>>> from robobk.vision.camera import CameraModel
>>> cam = CameraModel(640, 480, 500.0, 500.0, 320.0, 240.0)
>>> X = np.eye(4); X[:3, 3] = (-0.1, -0.07, 0.5)
>>> img = render_board(cam, X, (9, 6), 0.025)
>>> find_corners(img, (9, 6)).shape
(54, 1, 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import RobobkError
from .camera import CameraModel, camera_pose

__all__ = ["CalibrationError", "parse_board", "board_points", "find_corners", "render_board",
           "calibrate_intrinsics", "calibrate_handeye", "IntrinsicsResult", "HandEyeResult",
           "HANDEYE_LIMITS"]

#: what a hand–eye solution must meet before it is written (``robobk calibrate handeye``
#: takes the two spreads as options within these ranges; docs/vision.md):
#: ``min_turn_deg`` — a motion between two views counts as informative when the forearm
#: turns by at least this much; ``min_axis_deg`` — two informative motions must turn about
#: axes at least this far apart (Tsai's and the other methods need two non-parallel
#: rotation axes); ``max_mount_m`` — the camera sits on the forearm, so a mount farther than
#: this from DH frame 3 is not a mount; ``spread_mm`` / ``spread_deg`` — the default largest
#: spread of the board's pose in the base frame over the views (the board stays put) and
#: their allowed ranges.
from .limits import HANDEYE_LIMITS  # noqa: E402  (plain data, read by the command line too)


class CalibrationError(RobobkError):
    """Calibration input that cannot give an answer (too few views, no board found...)."""


def parse_board(text: str) -> tuple[int, int]:
    """``'9x6'`` → ``(9, 6)``: the board's inner corners, columns × rows."""
    try:
        c, r = (int(x) for x in str(text).lower().split("x"))
        if c < 2 or r < 2:
            raise ValueError
    except ValueError:
        raise CalibrationError(f"--board: expected inner corners as COLSxROWS (e.g. 9x6), "
                               f"found {text!r}") from None
    return c, r


def board_points(board, square: float) -> np.ndarray:
    """The inner corners in the board's frame (z = 0), row by row, (N, 3) float32."""
    c, r = board
    g = np.mgrid[0:c, 0:r].T.reshape(-1, 2) * float(square)
    return np.hstack([g, np.zeros((len(g), 1))]).astype(np.float32)


def find_corners(image, board):
    """Sub-pixel inner corners (N, 1, 2) or ``None`` when the board is not found."""
    import cv2

    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    ok, corners = cv2.findChessboardCorners(gray, tuple(board),
                                            cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE)
    if not ok:
        return None
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)
    return cv2.cornerSubPix(gray, corners, (7, 7), (-1, -1), crit)


def render_board(camera: CameraModel, X_CB, board, square: float, px_per_square: int = 40,
                 with_mask: bool = False, margin: float = 0.0):
    """A grey image of the board (``board`` inner corners) at pose ``X_CB`` in the camera
    (the pinhole of ``camera.K``); ``margin``: a white border that many squares wide (the
    paper of a printed board); ``with_mask``: ``(image, mask)``, the mask 255 where the
    board is."""
    import cv2

    c, r = board
    s = px_per_square
    tex = np.zeros(((r + 1) * s, (c + 1) * s), np.uint8)
    for i in range(r + 1):
        for j in range(c + 1):
            if (i + j) % 2 == 0:
                tex[i * s:(i + 1) * s, j * s:(j + 1) * s] = 255
    m = int(round(margin * s))
    tex = np.pad(tex, m, constant_values=255)
    # texture pixel (x, y) ↔ board point ((x − s − m)/s·square, (y − s − m)/s·square, 0):
    # corner (0, 0) of the inner grid is texture pixel (s + m, s + m)
    o = -square * (s + m) / s
    S = np.array([[square / s, 0, o], [0, square / s, o], [0, 0, 1.0]])
    X = np.asarray(X_CB, float)
    H = camera.K @ np.column_stack([X[:3, 0], X[:3, 1], X[:3, 3]]) @ S
    img = cv2.warpPerspective(tex, H, (camera.width, camera.height), flags=cv2.INTER_AREA,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    mask = cv2.warpPerspective(np.full_like(tex, 255), H, (camera.width, camera.height),
                               flags=cv2.INTER_NEAREST, borderValue=0)
    out = np.where(mask > 0, img, 128).astype(np.uint8)       # the board on a mid-grey ground
    out = np.repeat(out[:, :, None], 3, axis=2)
    return (out, mask) if with_mask else out


@dataclass(frozen=True)
class IntrinsicsResult:
    camera: CameraModel
    rms_px: float
    images_used: list
    rejected: list
    rvecs: list
    tvecs: list

    def to_dict(self) -> dict:
        c = self.camera
        return {"fx": round(c.fx, 4), "fy": round(c.fy, 4), "cx": round(c.cx, 4), "cy": round(c.cy, 4),
                "dist": [round(d, 6) for d in c.dist], "rms_px": round(self.rms_px, 4),
                "images_used": self.images_used, "rejected": self.rejected,
                "width": c.width, "height": c.height}


def calibrate_intrinsics(images, board, square: float, names=None, base: CameraModel | None = None,
                         fix_distortion: bool = False) -> IntrinsicsResult:
    """Fit intrinsics to chessboard views (``images``: RGB/grey arrays; ``names`` for the report)."""
    import cv2

    names = list(names) if names is not None else [f"#{i}" for i in range(len(images))]
    obj = board_points(board, square)
    objs, imgs, used, rejected = [], [], [], []
    size = None
    for name, im in zip(names, images):
        if size is None:
            size = (im.shape[1], im.shape[0])
        elif (im.shape[1], im.shape[0]) != size:
            raise CalibrationError(f"{name}: image is {im.shape[1]}×{im.shape[0]}, the first was "
                                   f"{size[0]}×{size[1]}: one camera, one size")
        c = find_corners(im, board)
        if c is None:
            rejected.append(name)
            continue
        objs.append(obj)
        imgs.append(c)
        used.append(name)
    if len(used) < 3:
        raise CalibrationError(f"the {board[0]}x{board[1]} board was found in {len(used)} of "
                               f"{len(names)} images; at least 3 views are needed")
    flags = 0
    if fix_distortion:
        flags |= (cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K1 | cv2.CALIB_FIX_K2
                  | cv2.CALIB_FIX_K3)
    rms, K, dist, rvecs, tvecs = cv2.calibrateCamera(objs, imgs, size, None, None, flags=flags)
    base = base or CameraModel(size[0], size[1], 1.0, 1.0, 0.0, 0.0)
    cam = base.with_intrinsics(K[0, 0], K[1, 1], K[0, 2], K[1, 2], np.ravel(dist)[:5],
                               size[0], size[1])
    return IntrinsicsResult(cam, float(rms), used, rejected, list(rvecs), list(tvecs))


@dataclass(frozen=True)
class HandEyeResult:
    X_3C: np.ndarray
    views_used: int
    method: str
    residual_mm: float          # spread of the board's position in the base frame over views
    residual_deg: float

    def to_dict(self) -> dict:
        from .camera import matrix_to_quat

        return {"translation": [round(float(x), 6) for x in self.X_3C[:3, 3]],
                "quaternion_xyzw": [round(float(x), 8) for x in matrix_to_quat(self.X_3C[:3, :3])],
                "views_used": self.views_used, "method": self.method,
                "residual_mm": round(self.residual_mm, 3), "residual_deg": round(self.residual_deg, 3)}


def _rot_angle_deg(R):
    return math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2))))


def _motion_problem(Rg) -> str | None:
    """Why the forearm's rotations over the views cannot determine a mount, or ``None``:
    fewer than two informative motions (a turn of ``min_turn_deg`` or more) about axes at
    least ``min_axis_deg`` apart."""
    import cv2

    turn, apart = HANDEYE_LIMITS["min_turn_deg"], HANDEYE_LIMITS["min_axis_deg"]
    axes, largest = [], 0.0
    for i in range(len(Rg)):
        for j in range(i + 1, len(Rg)):
            v = np.ravel(cv2.Rodrigues(np.asarray(Rg[i]).T @ np.asarray(Rg[j]))[0])
            ang = math.degrees(float(np.linalg.norm(v)))
            largest = max(largest, ang)
            if ang >= turn:
                axes.append(v / np.linalg.norm(v))
    if not axes:
        return (f"the forearm turned by at most {largest:.1f}° between views; expected turns of "
                f"{turn:g}° or more (move joints 1, 2 and 3 between views, not only the spoon)")
    spread = max(math.degrees(math.acos(min(1.0, abs(float(a @ b))))) for a in axes for b in axes)
    if spread < apart:
        return (f"the forearm turned about one axis only (its rotation axes lie within "
                f"{spread:.1f}° of each other); expected two axes at least {apart:g}° apart "
                f"(turn joint 1 and joints 2/3 between views)")
    return None


def _solution_problem(X, res_mm, res_deg, max_mm, max_deg) -> str | None:
    """Why a solved mount is not a mount, or ``None``."""
    R, t = X[:3, :3], X[:3, 3]
    if not np.all(np.isfinite(X)):
        return "OpenCV's calibrateHandEye returned a non-finite mount"
    if np.allclose(R, np.eye(3), atol=1e-12) and np.allclose(t, 0.0, atol=1e-12):
        return ("OpenCV's calibrateHandEye failed (it returned the zero mount: not enough "
                "informative motions)")
    if abs(np.linalg.det(R) - 1.0) > 1e-6 or not np.allclose(R.T @ R, np.eye(3), atol=1e-6):
        return "OpenCV's calibrateHandEye returned a rotation that is not a rotation"
    if float(np.linalg.norm(t)) > HANDEYE_LIMITS["max_mount_m"]:
        return (f"the mount is {np.linalg.norm(t) * 1000:.0f} mm from the forearm's frame; "
                f"expected at most {HANDEYE_LIMITS['max_mount_m'] * 1000:.0f} mm (the camera is "
                f"on the forearm)")
    if res_mm > max_mm or res_deg > max_deg:
        return (f"the board's pose spreads by {res_mm:.2f} mm / {res_deg:.2f}° over the views; "
                f"expected at most {max_mm:g} mm / {max_deg:g}° (wrong intrinsics, joint angles "
                f"that are not the arm's, a board that moved, or blurred views)")
    return None


def calibrate_handeye(joints, images, camera: CameraModel, board, square: float, arm=None,
                      method: str = "tsai", max_spread_mm: float | None = None,
                      max_spread_deg: float | None = None) -> HandEyeResult:
    """The camera's mount on the forearm (DH frame 3) from views of a fixed board.

    Raises :class:`CalibrationError` (nothing to write) when the views cannot determine
    the mount (:func:`_motion_problem`) or the solution is degenerate or inconsistent
    (:func:`_solution_problem`: OpenCV's failure, a non-rotation, a mount off the forearm,
    the board's spread beyond ``max_spread_mm`` / ``max_spread_deg``, by default
    :data:`HANDEYE_LIMITS`)."""
    import cv2

    methods = {"tsai": cv2.CALIB_HAND_EYE_TSAI, "park": cv2.CALIB_HAND_EYE_PARK,
               "horaud": cv2.CALIB_HAND_EYE_HORAUD, "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS}
    if method not in methods:
        raise CalibrationError(f"--method: expected one of {', '.join(methods)}, found {method!r}")
    obj = board_points(board, square)
    identity = camera.with_mount(np.eye(4))
    Rg, tg, Rt, tt, T3 = [], [], [], [], []
    for q, im in zip(joints, images):
        c = find_corners(im, board)
        if c is None:
            continue
        ok, rvec, tvec = cv2.solvePnP(obj, c, camera.K, np.asarray(camera.dist, float))
        if not ok:
            continue
        X3 = camera_pose(q, identity, arm)            # forearm frame in the base frame
        Rg.append(X3[:3, :3])
        tg.append(X3[:3, 3].reshape(3, 1))
        Rt.append(cv2.Rodrigues(rvec)[0])
        tt.append(tvec.reshape(3, 1))
        T3.append(X3)
    if len(Rg) < 3:
        raise CalibrationError(f"the board was found in {len(Rg)} of {len(images)} views; "
                               f"hand–eye calibration needs at least 3 (better 10+, with rotations "
                               f"about different axes)")
    why = _motion_problem(Rg)
    if why is not None:
        raise CalibrationError(f"hand–eye calibration refused: {why}; nothing written")
    R, t = cv2.calibrateHandEye(Rg, tg, Rt, tt, method=methods[method])
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = R, np.ravel(t)
    # consistency: the board's pose in the base frame should be the same from every view
    boards = []
    for X3, Rb, tb in zip(T3, Rt, tt):
        X_CB = np.eye(4)
        X_CB[:3, :3], X_CB[:3, 3] = Rb, np.ravel(tb)
        boards.append(X3 @ X @ X_CB)
    p = np.array([b[:3, 3] for b in boards])
    res_mm = float(np.max(np.linalg.norm(p - p.mean(0), axis=1))) * 1000
    res_deg = max(_rot_angle_deg(boards[0][:3, :3].T @ b[:3, :3]) for b in boards)
    max_mm = HANDEYE_LIMITS["spread_mm"] if max_spread_mm is None else max_spread_mm
    max_deg = HANDEYE_LIMITS["spread_deg"] if max_spread_deg is None else max_spread_deg
    why = _solution_problem(X, res_mm, res_deg, max_mm, max_deg)
    if why is not None:
        raise CalibrationError(f"hand–eye calibration refused: {why}; nothing written")
    return HandEyeResult(X, len(Rg), method, res_mm, res_deg)
