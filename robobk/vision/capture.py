"""Capturing the hand–eye views: the arm moves through planned poses, the camera takes one
image at each, and the joint angles the arm *reports* there go into the views file.

:func:`plan_views` spreads the poses around a centre pose (the named pose ``look_at_bowl``,
from which the camera looks down at the bowl's place on the table): joint 1 turns the forearm about the vertical axis, joints
2 and 3 about the horizontal one, so the views determine the mount (the checks of
:func:`~robobk.vision.calibration.calibrate_handeye`).  :func:`capture_views` drives any
:class:`~robobk.plants.Plant` there with synchronised trapezoids, waits for each move to end
and the arm to settle, and writes ``view-NN.png`` and ``views.yaml`` (``{image,
joints_deg}``, the format ``robobk calibrate handeye --views`` reads).  Any fault the plant
reports (an e-stop, a limit, a stall, a lost link) ends the capture with
:class:`~robobk.errors.PlantFault`; a view without a frame is an error too.

Examples
--------
>>> import numpy as np
>>> from robobk.kinematics import default_arm
>>> poses = plan_views(np.radians([0.0, 60.0, -100.0, 0.0]), default_arm(), n=6)
>>> len(poses), bool(np.ptp(poses[:, 0]) > 0 and np.ptp(poses[:, 1]) > 0)
(6, True)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import PlantFault
from .calibration import CalibrationError

__all__ = ["plan_views", "capture_views", "CAPTURE_LIMITS"]

#: the pattern's reach from the centre pose (degrees) and its bounds: the moves stay small,
#: near a pose the model checks (``--views`` within ``views``, the spreads fixed here)
from .limits import CAPTURE_LIMITS  # noqa: E402  (plain data, read by the command line too)

#: plant events that end a capture (anything but the end of a move)
_FAULTS = ("estop_pressed", "limit", "fault", "link_lost", "stall", "collision",
           "controller_reset", "move_stopped", "move_rejected", "move_cancelled")


def plan_views(centre, arm, n: int | None = None) -> np.ndarray:
    """``n`` poses (rows, DH radians) around ``centre``: joint 1 ± ``j1_deg`` and joints 2/3
    ± ``j23_deg`` on a Lissajous pattern (two axes of rotation in every few views), joint 4
    kept.  Raises :class:`CalibrationError` when a pose leaves the joint limits."""
    lo, hi = CAPTURE_LIMITS["views"]
    n = CAPTURE_LIMITS["default_views"] if n is None else int(n)
    if not lo <= n <= hi:
        raise CalibrationError(f"--views: expected {lo}..{hi} views, found {n}")
    c = np.asarray(centre, dtype=float).reshape(4)
    a1, a23 = math.radians(CAPTURE_LIMITS["j1_deg"]), math.radians(CAPTURE_LIMITS["j23_deg"])
    out = []
    for k in range(n):
        s = 2 * math.pi * k / n
        out.append(c + [a1 * math.cos(s), a23 * math.sin(s), -a23 * math.sin(2 * s), 0.0])
    poses = np.array(out)
    lower, upper = np.asarray(arm.lower), np.asarray(arm.upper)
    bad = np.argwhere((poses < lower) | (poses > upper))
    if len(bad):
        k, j = bad[0]
        raise CalibrationError(f"view {k}: expected J{j + 1} within "
                               f"{math.degrees(lower[j]):g}..{math.degrees(upper[j]):g} deg, "
                               f"found {math.degrees(poses[k, j]):.1f} deg (move the centre pose)")
    return poses


def _wait_move(plant, move_id: int, timeout_s: float) -> None:
    deadline = plant.now() + timeout_s
    while plant.now() < deadline:
        plant.advance(0.05)
        for ev in plant.events():
            if ev.name == "move_done" and ev.data.get("move_id") == move_id:
                return
            if ev.name in _FAULTS:
                plant.stop()
                raise PlantFault(f"capture stopped: {ev.name} {ev.data}")
    plant.stop()
    raise PlantFault(f"capture stopped: the move did not end within {timeout_s:g} s")


def capture_views(plant, grab, poses, out_dir, arm, speed_scale: float = 0.25,
                  settle_s: float = 0.5, timeout_s: float = 30.0) -> list[dict]:
    """Move ``plant`` through ``poses`` and take a view at each (see the module notes).

    ``grab()`` returns the camera's latest :class:`~robobk.plants.CameraFrame` (or ``None``);
    the image is written as PNG.  The arm ends back where it started.  Returns the views
    as written to ``out_dir/views.yaml``."""
    import cv2
    import yaml

    from ..motion import trapezoid

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    views = []
    home = np.asarray(plant.joint_state().q, dtype=float)
    for k, q in enumerate(list(poses) + [home]):
        start = np.asarray(plant.joint_state().q, dtype=float)
        _wait_move(plant, plant.move(trapezoid(start, q, arm, scale=speed_scale), tag="capture"),
                   timeout_s)
        if k == len(poses):
            break                                     # back where it started: done
        plant.advance(settle_s)
        reported = np.asarray(plant.joint_state().q, dtype=float)
        frame = grab()
        if frame is None or getattr(frame, "image", None) is None:
            raise PlantFault(f"capture stopped: no camera frame at view {k}")
        name = f"view-{k:02d}.png"
        cv2.imwrite(str(out / name), cv2.cvtColor(np.asarray(frame.image), cv2.COLOR_RGB2BGR))
        views.append({"image": name, "joints_deg": [round(math.degrees(x), 6) for x in reported]})
    (out / "views.yaml").write_text(
        "# robobk calibrate capture: one view per pose, the joints the arm reported there\n"
        + yaml.safe_dump(views, sort_keys=False, default_flow_style=None), encoding="utf-8")
    return views
