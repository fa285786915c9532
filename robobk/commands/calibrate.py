"""``robobk calibrate intrinsics|handeye``: the arm camera's intrinsics and its mount on the forearm.

Both write ROS ``camera_info`` YAML (the seed's format, read by the vision and
the Drake plant; see :mod:`robobk.vision.camera`).

``intrinsics IMAGE... --board 9x6 --square 0.025 --out FILE``: chessboard
views (the board given by its inner corners).  ``handeye --views FILE
--camera-file FILE --board 9x6 --square M --out FILE``: eye-in-hand, from a
YAML list of ``{image: PATH, joints_deg: [q1, q2, q3, q4]}`` (the arm's
reported joints when each image was taken; paths relative to the list).
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["register"]


def register(subparsers) -> None:
    from ..argtypes import integer, number
    from ..vision.limits import CAPTURE_LIMITS, HANDEYE_LIMITS

    p = subparsers.add_parser("calibrate", help="calibrate the arm camera (intrinsics, hand-eye)",
                              description="Camera calibration into ROS camera_info YAML (docs/vision.md).")
    sub = p.add_subparsers(dest="calibrate_command", metavar="SUBCOMMAND")
    i = sub.add_parser("intrinsics", help="intrinsics from chessboard images")
    i.add_argument("images", nargs="+", metavar="IMAGE")
    _board(i)
    i.add_argument("--camera-file", metavar="FILE", default=None,
                   help="keep this file's mount and name (default models/camera.yaml)")
    i.set_defaults(func=run_intrinsics)
    h = sub.add_parser("handeye", help="the camera's mount on the forearm (eye-in-hand)")
    h.add_argument("--views", metavar="FILE", required=True,
                   help="YAML list of {image: PATH, joints_deg: [4 numbers]}")
    h.add_argument("--camera-file", metavar="FILE", default=None,
                   help="the calibrated intrinsics (default models/camera.yaml)")
    h.add_argument("--method", default="tsai", choices=("tsai", "park", "horaud", "daniilidis"))
    lo_mm, hi_mm = HANDEYE_LIMITS["spread_mm_range"]
    lo_deg, hi_deg = HANDEYE_LIMITS["spread_deg_range"]
    h.add_argument("--max-spread-mm", type=number(lo_mm, hi_mm), default=HANDEYE_LIMITS["spread_mm"],
                   metavar="MM", help="refuse when the board's position spreads more than this over "
                   f"the views ({lo_mm:g}..{hi_mm:g}; default {HANDEYE_LIMITS['spread_mm']:g})")
    h.add_argument("--max-spread-deg", type=number(lo_deg, hi_deg),
                   default=HANDEYE_LIMITS["spread_deg"], metavar="DEG",
                   help="refuse when the board's orientation spreads more than this "
                   f"({lo_deg:g}..{hi_deg:g}; default {HANDEYE_LIMITS['spread_deg']:g})")
    _board(h)
    h.set_defaults(func=run_handeye)
    lo, hi = CAPTURE_LIMITS["views"]
    c = sub.add_parser("capture", help="move the arm through planned poses and take the hand-eye "
                                       "views (writes DIR/views.yaml and the images)",
                       description="Moves the arm (homed first) through --views poses around "
                                   "the named pose look_at_bowl, takes one image at each and "
                                   "writes the views file for calibrate handeye: the board lies "
                                   "flat where the bowl goes, nothing else within reach "
                                   "(docs/build.md).")
    c.add_argument("--port", required=True, help="serial port, or 'sim' (the firmware in simavr)")
    c.add_argument("--hardware", metavar="FILE", default=None,
                   help="the hardware file robobk doctor wrote (required on a real port)")
    c.add_argument("--camera", metavar="SRC", default=None,
                   help="the arm camera (required on a real port; with --port sim the twin's "
                        "rendered view, a 9x6 board of 0.025 m squares where the bowl goes)")
    c.add_argument("--out", metavar="DIR", required=True, help="where views.yaml and the images go")
    c.add_argument("--views", type=integer(lo, hi), default=CAPTURE_LIMITS["default_views"],
                   help=f"number of views ({lo}..{hi}; default {CAPTURE_LIMITS['default_views']})")
    c.add_argument("--speed-scale", type=number(0.05, 0.5), default=0.25, metavar="F",
                   help="fraction of the joints' speed and acceleration (0.05..0.5; default 0.25)")
    c.set_defaults(func=run_capture)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])


def _board(p):
    p.add_argument("--board", required=True, metavar="COLSxROWS", help="inner corners, e.g. 9x6")
    p.add_argument("--square", type=float, required=True, metavar="METRES", help="square size (m)")
    p.add_argument("--out", metavar="FILE", required=True, help="camera_info YAML to write")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")


def _read(path):
    import cv2

    from ..errors import RobobkError

    p = Path(path)
    if not p.is_file():
        raise RobobkError(f"{p}: no such image file")
    from ..vision.imageio import read_image

    return read_image(p, cv2.IMREAD_GRAYSCALE)     # the header's size checked before decoding


def _square(args):
    from ..vision.calibration import CalibrationError, parse_board

    if not args.square > 0:
        raise CalibrationError(f"--square: expected a positive size in metres, found {args.square}")
    return parse_board(args.board), float(args.square)


def _report(args, d: dict, text: str) -> int:
    print(json.dumps(d) if args.json else f"{text} → {args.out}")
    return 0


def run_intrinsics(args) -> int:
    from ..vision.calibration import calibrate_intrinsics
    from ..vision.camera import load_camera, save_camera

    board, square = _square(args)
    base = load_camera(args.camera_file)
    images = [_read(p) for p in args.images]
    res = calibrate_intrinsics(images, board, square, names=args.images, base=base)
    save_camera(res.camera, args.out, comment=f"robobk calibrate intrinsics: {len(res.images_used)} views "
                                                f"of a {args.board} board, rms {res.rms_px:.3f} px")
    d = res.to_dict()
    return _report(args, d, f"fx {d['fx']}  fy {d['fy']}  cx {d['cx']}  cy {d['cy']}  rms {d['rms_px']} px  "
                            f"({len(res.images_used)} images used, {len(res.rejected)} without the board)")


def run_handeye(args) -> int:
    import math

    from ..config.schema import load_data_yaml
    from ..errors import DataFileError
    from ..vision.calibration import calibrate_handeye
    from ..vision.camera import load_camera, save_camera

    board, square = _square(args)
    cam = load_camera(args.camera_file)
    vpath = Path(args.views)
    ydoc = load_data_yaml(vpath)               # the project's bounded YAML reader
    views = ydoc.data
    if not isinstance(views, list) or not views:
        raise DataFileError(vpath, None, "a list of {image, joints_deg}", type(views).__name__)
    joints, images = [], []
    for k, v in enumerate(views):
        try:
            q = [math.radians(float(x)) for x in v["joints_deg"]]
            img = v["image"]
            if len(q) != 4 or not isinstance(img, str):
                raise ValueError
        except (TypeError, KeyError, ValueError):
            raise DataFileError(vpath, ydoc.where((k,)) or f"item {k}", "{image: PATH, joints_deg: [4 numbers]}",
                                repr(v)) from None
        joints.append(q)
        images.append(_read(vpath.parent / img))
    # a failed or ill-conditioned solution is a calibration that failed, not bad input:
    # exit 1 (as a failing check), the reason on stderr, no file written
    from ..vision.calibration import CalibrationError

    try:
        res = calibrate_handeye(joints, images, cam, board, square, method=args.method,
                                max_spread_mm=args.max_spread_mm,
                                max_spread_deg=args.max_spread_deg)
    except CalibrationError as exc:
        import sys

        print(f"robobk calibrate handeye: failed: {exc}", file=sys.stderr)
        return 1
    save_camera(cam.with_mount(res.X_3C), args.out,
                comment=f"robobk calibrate handeye: {res.views_used} views, {res.method}, board spread "
                        f"{res.residual_mm:.2f} mm / {res.residual_deg:.2f} deg")
    d = res.to_dict()
    return _report(args, d, f"mount translation {d['translation']} m, quaternion {d['quaternion_xyzw']} "
                            f"({res.views_used} views; board spread {d['residual_mm']} mm, "
                            f"{d['residual_deg']}°)")


def _check_clearance(poses, start, arm, sc) -> None:
    """Every planned pose, and the joint-space line to it, keeps the scenario's collision
    clearance from the arm itself, the table, the bowl and the person (Drake, the model's
    scene); CalibrationError before the port is opened otherwise."""
    import numpy as np

    from verification.model.scene import ModelScene

    from ..vision.calibration import CalibrationError

    scene = ModelScene(sc, arm)
    clear = sc.checks.collision_clearance_mm / 1000.0
    prev = np.asarray(start, dtype=float)
    for k, q in enumerate(list(poses) + [start]):
        n = max(2, int(np.ceil(np.max(np.abs(q - prev)) / np.radians(0.5))) + 1)
        for s in np.linspace(0.0, 1.0, n):
            d, a, b = scene.min_distance(prev + s * (q - prev))
            if d < clear:
                raise CalibrationError(
                    f"capture view {k}: expected {clear * 1000:g} mm of clearance along the move, "
                    f"found {d * 1000:.1f} mm between {a} and {b}; nothing moved")
        prev = np.asarray(q, dtype=float)


def _fresh(source, flush: int = 5):
    """``grab()`` for a camera source: a live camera's driver queues a few frames, so the
    latest of ``flush`` reads is taken (one taken after the arm has settled); a recording or a
    folder gives its next image."""
    def grab():
        frame = None
        for _ in range(flush if getattr(source, "is_file", True) is False else 1):
            frame = source.read() or frame
        return frame
    return grab


def run_capture(args) -> int:
    from ..config.options import load_options
    from ..config.paths import check_writable
    from ..config.poses import load_poses
    from ..config.scenario import default_scenario
    from ..errors import RobobkError
    from ..kinematics import default_arm
    from ..vision.capture import capture_views, plan_views

    real = args.port != "sim"
    out = Path(args.out)
    if (out / "views.yaml").exists():
        raise RobobkError(f"--out {out}: expected a directory without a views file, found "
                          f"{out / 'views.yaml'} (choose a new --out)")
    check_writable(out / "views.yaml", "--out")
    if real and not args.camera:
        raise RobobkError(f"--camera: expected the arm camera on a real port, found none (the "
                          f"views are its images)")
    sc, arm = default_scenario(), default_arm()
    poses = load_poses(scenario=sc)
    home = poses["home"]
    opts = load_options(args.hardware, None if real else home, measured=real)
    planned = plan_views(poses["look_at_bowl"], arm, args.views)
    # the homed arm parks at home; every move, from there through the views and back, first
    _check_clearance(planned, home, arm, sc)
    source = None
    if args.camera:
        from ..vision.sources import open_source
        source = open_source(args.camera)
    twin = plant = None
    try:
        from ..plants.serial import SerialPlant

        if not real and source is None:
            from ..plants.drake import DrakePlant, DrakePlantOptions
            twin = DrakePlant(sc, None, DrakePlantOptions(camera=True), q0=home)
        plant = SerialPlant(args.port, arm=arm, options=opts, twin=twin, require_stored_home=real)
        if source is not None:
            grab = _fresh(source)
        else:                              # --port sim: the twin's view of the docs' board
            from ..sim.board import BoardOnTable
            grab = BoardOnTable(twin)
        capture_views(plant, grab, planned, out, arm, speed_scale=args.speed_scale)
    finally:
        if plant is not None:
            plant.close()
        elif twin is not None:
            twin.close()
        if source is not None:
            source.close()
    print(f"wrote {len(planned)} views to {out / 'views.yaml'}; next: robobk calibrate handeye "
          f"--views {out / 'views.yaml'} --camera-file CAMERA.yaml --board COLSxROWS --square M "
          "--out CAMERA.yaml")
    return 0
