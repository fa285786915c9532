"""``robobk vision detect|live``: the face and mouth detector on an image, a camera or a recording.

``detect IMAGE``: exit 0 when a face was found, 1 when none, 2 for bad input
(not an image, unreadable).  ``live --camera SRC``: every frame of a camera
(index, device, URL), a video or a folder of images, drawn to ``--out`` (a
video) and, with ``--json``, reported per frame against the recording's truth
when it has one (``REC.mp4.truth.jsonl`` or the folder's ``truth.jsonl``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["register"]


def register(subparsers) -> None:
    p = subparsers.add_parser("vision", help="run the face/mouth detector on an image, a camera or a video",
                              description="Face and mouth detection on pixels (docs/vision.md).")
    sub = p.add_subparsers(dest="vision_command", metavar="SUBCOMMAND")
    d = sub.add_parser("detect", help="faces in one image (exit 0 found, 1 none, 2 bad input)")
    d.add_argument("image", metavar="IMAGE")
    _common(d)
    d.add_argument("--annotate", metavar="OUT", default=None, help="write the image with the detections drawn")
    d.set_defaults(func=run_detect)
    lv = sub.add_parser("live", help="detection drawn on a camera, a video or an image folder")
    lv.add_argument("--camera", metavar="SRC", required=True,
                    help="camera index (0), device (/dev/video0), URL, video file or image folder")
    _common(lv)
    lv.add_argument("--out", metavar="FILE", default=None, help="write the annotated frames as a video")
    lv.add_argument("--max-frames", type=int, default=None, metavar="N", help="stop after N frames")
    lv.set_defaults(func=run_live)
    p.set_defaults(func=lambda a: (p.print_help(sys.stderr), 2)[1])


def _common(p):
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--camera-file", metavar="FILE", default=None,
                   help="camera intrinsics (ROS camera_info YAML; default models/camera.yaml)")
    p.add_argument("--vision-file", metavar="FILE", default=None,
                   help="detector settings (default models/vision.yaml)")
    p.add_argument("--detector", choices=("mesh", "haar"), default=None,
                   help="face detector (default: the settings file's)")


def _vision(args):
    from dataclasses import replace

    from ..vision.camera import load_camera
    from ..vision.params import load_vision_params
    from ..vision.pipeline import Vision

    params = load_vision_params(args.vision_file)
    if args.detector:
        params = replace(params, face=replace(params.face, detector=args.detector))
    return Vision(load_camera(args.camera_file), params)


def run_detect(args) -> int:
    import cv2

    from ..errors import RobobkError

    path = Path(args.image)
    if not path.is_file():
        raise RobobkError(f"{path}: no such image file")
    from ..vision.imageio import read_image

    bgr = read_image(path, cv2.IMREAD_COLOR)       # the header's size checked before decoding
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    vision = _vision(args)
    cam = vision.camera
    if (rgb.shape[1], rgb.shape[0]) != (cam.width, cam.height):
        # distances need the focal length at this image's size: scale the calibrated one
        s = rgb.shape[1] / cam.width
        vision.camera = cam.with_intrinsics(cam.fx * s, cam.fy * s, cam.cx * s, cam.cy * s,
                                            width=rgb.shape[1], height=rgb.shape[0])
    faces = vision.detector.detect(rgb, fx=vision.camera.fx)
    if args.annotate:
        from ..vision.pipeline import annotate
        cv2.imwrite(args.annotate, annotate(rgb, faces))
    if args.json:
        print(json.dumps({"image": str(path), "detector": vision.name,
                          "faces": [f.to_dict() for f in faces]}))
    else:
        print(f"{path}: {len(faces)} face(s) ({vision.name})")
        for f in faces:
            d = f.to_dict()
            print(f"  box {d['box']}  mouth {d['mouth']}  open {d['mouth_open']}  "
                  f"confidence {d['confidence']}  distance {d['distance_m']} m")
    return 0 if faces else 1


def run_live(args) -> int:
    import math

    import cv2
    import numpy as np

    from ..vision.pipeline import annotate
    from ..vision.sources import open_source

    vision = _vision(args)
    src = open_source(args.camera)
    writer = None
    per_frame, errors, found, n = [], [], 0, 0
    try:
        while args.max_frames is None or n < args.max_frames:
            frame = src.read()
            if frame is None:
                break
            n += 1
            faces = vision.faces(frame)
            found += bool(faces)
            rec = {"t": round(frame.time, 3), "faces": [f.to_dict() for f in faces]}
            truth = dict(frame.truth or {})
            if truth:
                rec["truth"] = truth
                px = truth.get("mouth_px")
                if faces and px is not None and truth.get("mouth_visible", True):
                    e = math.dist(faces[0].mouth, px)
                    rec["mouth_error_px"] = round(e, 2)
                    errors.append(e)
            per_frame.append(rec)
            if args.out:
                img = annotate(frame.image, faces, text=f"t={frame.time:.2f}s")
                if writer is None:
                    h, w = img.shape[:2]
                    writer = cv2.VideoWriter(args.out, cv2.VideoWriter_fourcc(*"mp4v"),
                                             getattr(src, "fps", 10.0), (w, h))
                writer.write(img)
            if not args.json:
                print(f"t={frame.time:7.2f}  faces {len(faces)}"
                      + (f"  mouth {faces[0].to_dict()['mouth']}" if faces else ""))
    finally:
        src.close()
        if writer is not None:
            writer.release()
    summary = {"camera": str(args.camera), "detector": vision.name, "frames": n, "faces_found": found,
               "mouth_error_px": None if not errors else
               {"median": round(float(np.median(errors)), 2), "p95": round(float(np.percentile(errors, 95)), 2)},
               "per_frame": per_frame}
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{n} frames, a face in {found}")
    return 0
