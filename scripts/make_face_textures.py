"""Make the simulated person's face: a photograph texture on a quad, mouth closed and open.

The photograph is scikit-image's ``astronaut`` sample (Eileen Collins, NASA,
public domain; it ships inside the scikit-image wheel).  The mouth is painted
closed (lips over the teeth) and open (a dark oval inside the lips); each
version is a PNG, an MTL naming it and an OBJ quad sized so the photograph's
eyes are ``EYE_DISTANCE_M`` apart, with its mouth at the origin.  The person
model poses the quad so that origin is ``person::mouth``.

The caregiver (a second person, standing beside the seat: ``models/scene/caregiver.sdf``)
wears matplotlib's ``grace_hopper.jpg`` sample (U.S. Navy photograph, public domain; it ships
inside the matplotlib wheel), written the same way as ``caregiver_face.{png,mtl,obj}``.

    .venv/bin/python scripts/make_face_textures.py      # rewrites models/scene/face_*, caregiver_face.*
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

OUT = Path(__file__).resolve().parents[1] / "models" / "scene"
# x0, y0, x1, y1 in astronaut.png (512 × 512); 128 px wide, so a texture row is a whole number
# of 4-byte words (OpenGL's default unpack alignment: Drake's GL renderer reads it as is)
CROP = (158, 60, 286, 200)
MOUTH_PX = (222.5, 145.0)           # the mouth centre in astronaut.png, labelled by hand
EYES_PX = 45.0                      # distance between the pupils in astronaut.png, labelled by hand
EYE_DISTANCE_M = 0.063              # the nominal IPD the detectors assume (models/vision.yaml)


def textures():
    from skimage import data

    im = data.astronaut().copy()
    closed, opened = im.copy(), im.copy()
    cv2.ellipse(closed, (223, 146), (20, 7), 0, 0, 360, (178, 95, 95), -1, cv2.LINE_AA)
    cv2.line(closed, (204, 145), (242, 145), (110, 50, 55), 2, cv2.LINE_AA)
    cv2.ellipse(opened, (223, 150), (19, 14), 0, 0, 360, (178, 95, 95), -1, cv2.LINE_AA)
    cv2.ellipse(opened, (223, 150), (15, 10), 0, 0, 360, (45, 15, 20), -1, cv2.LINE_AA)
    cv2.ellipse(opened, (223, 142), (14, 3), 0, 0, 360, (235, 230, 220), -1, cv2.LINE_AA)
    x0, y0, x1, y1 = CROP
    out = {}
    for name, img in (("face_closed", closed), ("face_open", opened)):
        c = img[y0:y1, x0:x1]
        # soften the painted mouth into the photograph
        m = c.copy()
        blur = cv2.GaussianBlur(c, (3, 3), 0)
        m[70:105, 195 - x0:255 - x0] = blur[70:105, 195 - x0:255 - x0]
        out[name] = m
    return out


# the caregiver: x0, y0, x1, y1 in grace_hopper.jpg (512 × 600), resized by half to 128 px wide
CARER_CROP = (140, 110, 396, 390)
CARER_MOUTH_PX = (268.7, 276.5)     # the mouth centre in grace_hopper.jpg (the face mesh's, checked)
CARER_EYES_PX = 85.0                # between the eye centres in grace_hopper.jpg (the face mesh's)


def _quad(name, what, out_dir, img, crop, mouth_px, m_per_px):
    """PNG + MTL + OBJ: ``img`` (the crop, any size) on a quad ``crop`` × ``m_per_px`` big,
    its mouth at the origin, facing −x (the image's right is −y, down is −z)."""
    x0, y0, x1, y1 = crop
    mu, mv = mouth_px
    W, H = x1 - x0, y1 - y0
    corners = [(x0, y1), (x1, y1), (x1, y0), (x0, y0)]
    cv2.imwrite(str(out_dir / f"{name}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    (out_dir / f"{name}.mtl").write_text(
        f"# {name}: {what}, see make_face_textures.py\n"
        f"newmtl {name}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd {name}.png\n")
    lines = [f"# {name}: a {W * m_per_px:.4f} x {H * m_per_px:.4f} m quad, the mouth at the origin, facing -x",
             f"mtllib {name}.mtl", f"o {name}"]
    for u, v in corners:
        lines.append(f"v 0 {-(u - mu) * m_per_px:.6f} {-(v - mv) * m_per_px:.6f}")
    for u, v in corners:
        lines.append(f"vt {(u - x0) / W:.6f} {1 - (v - y0) / H:.6f}")
    lines.append("vn -1 0 0")
    lines += [f"usemtl {name}", "f 1/1/1 2/2/1 3/3/1", "f 1/1/1 3/3/1 4/4/1"]
    (out_dir / f"{name}.obj").write_text("\n".join(lines) + "\n")


def write_caregiver(out_dir: Path = OUT):
    import matplotlib

    bgr = cv2.imread(str(Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"))
    x0, y0, x1, y1 = CARER_CROP
    crop = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)[y0:y1, x0:x1]
    img = cv2.resize(crop, ((x1 - x0) // 2, (y1 - y0) // 2), interpolation=cv2.INTER_AREA)
    _quad("caregiver_face", "matplotlib's grace_hopper photograph (U.S. Navy, public domain)",
          out_dir, img, CARER_CROP, CARER_MOUTH_PX, EYE_DISTANCE_M / CARER_EYES_PX)


def write(out_dir: Path = OUT):
    x0, y0, x1, y1 = CROP
    s = EYE_DISTANCE_M / EYES_PX                       # metres per photograph pixel
    mu, mv = MOUTH_PX
    W, H = x1 - x0, y1 - y0
    # person frame: the face looks along −x; the image's right is the person's left (−y), down is −z
    corners = [(x0, y1), (x1, y1), (x1, y0), (x0, y0)]        # bottom-left, bottom-right, top-right, top-left
    for name, img in textures().items():
        cv2.imwrite(str(out_dir / f"{name}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        (out_dir / f"{name}.mtl").write_text(
            f"# {name}: scikit-image's astronaut photograph (public domain), see make_face_textures.py\n"
            f"newmtl {name}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd {name}.png\n")
        lines = [f"# {name}: a {W * s:.4f} x {H * s:.4f} m quad, the mouth at the origin, facing -x",
                 f"mtllib {name}.mtl", f"o {name}"]
        for u, v in corners:
            lines.append(f"v 0 {-(u - mu) * s:.6f} {-(v - mv) * s:.6f}")
        for u, v in corners:
            lines.append(f"vt {(u - x0) / W:.6f} {1 - (v - y0) / H:.6f}")
        lines.append("vn -1 0 0")
        lines += [f"usemtl {name}", "f 1/1/1 2/2/1 3/3/1", "f 1/1/1 3/3/1 4/4/1"]
        (out_dir / f"{name}.obj").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    write()
    write_caregiver()
