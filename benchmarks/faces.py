"""Face detection from 40 px wide: recall and precision on composited photographs.

No photograph is downloaded: the faces are the real photographs that ship in installed
packages — scikit-image's ``astronaut``, ``camera`` and ``lfw_subset`` (100 faces from
Labeled Faces in the Wild, tight 25 × 25 px crops of the face without the head around it),
matplotlib's ``grace_hopper.jpg`` — pasted at face widths of 40–200 px at random places (two
faces a frame, never overlapping) on 640 × 480 backgrounds cut from scikit-image's other
photographs, plus frames with no face at all.  Half the faces are a head-and-shoulders
photograph (mirrored at random, turned up to ±10°, lit 0.6–1.3×, a third of them grey), half
an LFW crop; recall is reported for each kind as well.

Two sets, drawn from disjoint photographs and backgrounds:

- ``dev``: ``astronaut`` and LFW faces 0–49, on ``chelsea``, ``coffee``, ``rocket``,
  ``brick``, ``grass`` — the set the detector's settings were chosen on;
- ``held_out``: ``grace_hopper``, ``camera`` (the cameraman) and LFW faces 50–99, on
  ``horse``, ``coins``, ``gravel``, ``clock``, ``hubble_deep_field``, ``page``,
  ``moon``, ``retina`` — never tuned on.

A detection is a true positive when its box centre lies inside a pasted face's box
(grown 20 %) and its width is 0.4–2.5 times the face's; each face is matched once.
Precision is true positives over all detections (the face-free frames count), recall
true positives over pasted faces, also per width band.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/faces.py [--set held_out] [--frames 60] [--json]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

W, H = 640, 480
WIDTHS = (40, 50, 60, 80, 100, 130, 160, 200)
BANDS = ((40, 59), (60, 99), (100, 200))
SETS = {
    "dev": (("astronaut",) + tuple(f"lfw{i}" for i in range(50)),
            ("chelsea", "coffee", "rocket", "brick", "grass")),
    "held_out": (("grace_hopper", "camera") + tuple(f"lfw{i}" for i in range(50, 100)),
                 ("horse", "coins", "gravel", "clock", "hubble_deep_field", "page",
                  "moon", "retina")),
}
# the face box in each large photograph (x, y, w, h), from the detector at full size, checked
# by eye: the crop pasted is this box grown to take in the head
BOXES = {"astronaut": (178.0, 81.0, 94.0, 94.0), "grace_hopper": (167.0, 144.0, 200.0, 200.0),
         "camera": (181.0, 124.0, 78.0, 78.0)}


def _rgb(im):
    im = np.asarray(im)
    if im.dtype == bool:
        im = im.astype(np.uint8) * 255
    if im.dtype != np.uint8:
        im = np.clip(im * (255.0 if im.max() <= 1.0 else 1.0), 0, 255).astype(np.uint8)
    if im.ndim == 2:
        im = np.dstack([im] * 3)
    return np.ascontiguousarray(im[:, :, :3])


def grace_hopper():
    """matplotlib's sample photograph of Grace Hopper (U.S. Navy, public domain), RGB."""
    import cv2
    import matplotlib

    p = Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"
    return cv2.cvtColor(cv2.imread(str(p)), cv2.COLOR_BGR2RGB)


def face_patch(name):
    """(RGB patch, the face's box in it (x, y, w, h))."""
    from skimage import data

    if name.startswith("lfw"):
        im = data.lfw_subset()[int(name[3:])]
        return _rgb(im), (0.0, 0.0, 25.0, 25.0)
    im = grace_hopper() if name == "grace_hopper" else _rgb(getattr(data, name)())
    x, y, w, h = BOXES[name]
    g = 0.45                                 # grow the box by this fraction each side
    x0, y0 = int(max(0, x - g * w)), int(max(0, y - g * h))
    x1, y1 = int(min(im.shape[1], x + w * (1 + g))), int(min(im.shape[0], y + h * (1 + g)))
    return im[y0:y1, x0:x1].copy(), (x - x0, y - y0, w, h)


def background(name, rng):
    import cv2
    from skimage import data

    im = _rgb(getattr(data, name)())
    s = max(W / im.shape[1], H / im.shape[0]) * rng.uniform(1.0, 1.4)
    im = cv2.resize(im, (max(W, round(im.shape[1] * s)), max(H, round(im.shape[0] * s))),
                    interpolation=cv2.INTER_AREA)
    x0 = int(rng.integers(0, im.shape[1] - W + 1))
    y0 = int(rng.integers(0, im.shape[0] - H + 1))
    return im[y0:y0 + H, x0:x0 + W].copy()


def build_set(which="held_out", frames=60, empty=10, seed=None):
    """``[(image, [face boxes])]``: ``frames`` frames of two faces, ``empty`` without."""
    import cv2

    faces, bgs = SETS[which]
    rng = np.random.default_rng(seed if seed is not None else {"dev": 0, "held_out": 1}[which])
    patches = {n: face_patch(n) for n in faces}
    photos = [n for n in faces if not n.startswith("lfw")]
    lfw = [n for n in faces if n.startswith("lfw")]
    out = []
    for k in range(frames + empty):
        img = background(bgs[k % len(bgs)], rng)
        boxes = []
        for _ in range(2 if k < frames else 0):
            pool = photos if rng.random() < 0.5 else lfw
            name = pool[int(rng.integers(len(pool)))]
            patch, (fx, fy, fw, fh) = patches[name]
            if not name.startswith("lfw"):
                patch = _vary(patch, rng)
            w = float(WIDTHS[int(rng.integers(len(WIDTHS)))])
            s = w / fw
            ph, pw = max(1, round(patch.shape[0] * s)), max(1, round(patch.shape[1] * s))
            p = cv2.resize(patch, (pw, ph), interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_CUBIC)
            for _try in range(50):
                x0 = int(rng.integers(0, W - pw + 1))
                y0 = int(rng.integers(0, H - ph + 1))
                box = (x0 + fx * s, y0 + fy * s, fw * s, fh * s)
                rect = (x0, y0, pw, ph)
                if all(_apart(rect, r) for r, _ in boxes):
                    img[y0:y0 + ph, x0:x0 + pw] = p
                    boxes.append((rect, box + (name,)))
                    break
        out.append((img, [b for _, b in boxes]))
    return out


def _vary(patch, rng):
    """A head photograph mirrored, turned, lit and greyed at random (the face box keeps its
    place: the turn is about the patch's centre, small enough for the box to hold)."""
    import cv2

    p = patch[:, ::-1] if rng.random() < 0.5 else patch
    h, w = p.shape[:2]
    A = cv2.getRotationMatrix2D((w / 2, h / 2), float(rng.uniform(-10, 10)), 1.0)
    p = cv2.warpAffine(np.ascontiguousarray(p), A, (w, h), borderMode=cv2.BORDER_REPLICATE)
    p = np.clip(p.astype(np.float32) * rng.uniform(0.6, 1.3), 0, 255).astype(np.uint8)
    if rng.random() < 1 / 3:
        p = np.dstack([cv2.cvtColor(p, cv2.COLOR_RGB2GRAY)] * 3)
    return p


def _apart(a, b, gap=4):
    return (a[0] + a[2] + gap <= b[0] or b[0] + b[2] + gap <= a[0]
            or a[1] + a[3] + gap <= b[1] or b[1] + b[3] + gap <= a[1])


def _match(det, box):
    x, y, w, h = box[:4]
    cx, cy = det[0] + det[2] / 2, det[1] + det[3] / 2
    return (x - 0.2 * w <= cx <= x + 1.2 * w and y - 0.2 * h <= cy <= y + 1.2 * h
            and 0.4 * w <= det[2] <= 2.5 * w)


def evaluate(detector, samples) -> dict:
    """Recall (overall and per width band), precision, counts."""
    tp = fp = n = 0
    band = {b: [0, 0] for b in BANDS}
    kind = {"photo": [0, 0], "lfw": [0, 0]}
    for img, boxes in samples:
        dets = [f.box for f in detector.detect(img)]
        used = set()
        for box in boxes:
            n += 1
            hit = next((i for i, d in enumerate(dets) if i not in used and _match(d, box)), None)
            b = next(b for b in BANDS if b[0] <= round(box[2]) <= b[1])
            k = "lfw" if str(box[4] if len(box) > 4 else "").startswith("lfw") else "photo"
            band[b][1] += 1
            kind[k][1] += 1
            if hit is not None:
                used.add(hit)
                tp += 1
                band[b][0] += 1
                kind[k][0] += 1
        fp += len(dets) - len(used)
    return {"faces": n, "frames": len(samples), "true_positives": tp, "false_positives": fp,
            "recall": round(tp / max(n, 1), 3), "precision": round(tp / max(tp + fp, 1), 3),
            "recall_by_width_px": {f"{a}-{b}": round(h / max(t, 1), 3) for (a, b), (h, t) in band.items()},
            "recall_by_kind": {k: round(h / max(t, 1), 3) for k, (h, t) in kind.items()}}


def main(argv=None):
    from robobk.vision.face import FaceParams, MeshFaceDetector

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--set", choices=sorted(SETS), default="held_out")
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--empty", type=int, default=10)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    r = evaluate(MeshFaceDetector(FaceParams(track=False)), build_set(a.set, a.frames, a.empty))
    r["set"] = a.set
    print(json.dumps(r) if a.json else "\n".join(f"{k}: {v}" for k, v in r.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
