"""Reading image files within a pixel budget: the size is read from the header first.

An image file is small on disk and large once decoded: a 1 MB PNG of 16000 × 16000
pixels decodes to 768 MB (and OpenCV's own limit is 2³⁰ pixels).  :func:`read_image`
refuses, before decoding, a file that is not a regular file, one larger than
:data:`MAX_IMAGE_BYTES`, and one whose header gives more than :data:`MAX_IMAGE_PIXELS`
pixels or no size it can read (PNG, JPEG, BMP, TIFF, PPM/PGM).

>>> MAX_IMAGE_PIXELS == 7680 * 4320
True
"""

from __future__ import annotations

import struct
from pathlib import Path

__all__ = ["MAX_IMAGE_PIXELS", "MAX_IMAGE_BYTES", "image_size", "read_image"]

#: the most pixels an image read from a file may have: 8K UHD (7680 × 4320, 33 Mpx,
#: about 100 MB as 8-bit BGR); a camera frame or a calibration photo is well below
MAX_IMAGE_PIXELS = 7680 * 4320
#: the largest image file read (bytes)
MAX_IMAGE_BYTES = 64 * 1024 * 1024

_HEAD = 64 * 1024       # the header bytes read to find the size


def _jpeg(b: bytes):
    i = 2
    while i + 9 < len(b):
        if b[i] != 0xFF:
            return None
        marker = b[i + 1]
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        (n,) = struct.unpack(">H", b[i + 2:i + 4])
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            h, w = struct.unpack(">HH", b[i + 5:i + 9])
            return w, h
        i += 2 + n
    return None


def _tiff(b: bytes):
    end = "<" if b[:2] == b"II" else ">"
    (off,) = struct.unpack(end + "I", b[4:8])
    if off + 2 > len(b):
        return None
    (n,) = struct.unpack(end + "H", b[off:off + 2])
    got = {}
    for k in range(n):
        e = off + 2 + 12 * k
        if e + 12 > len(b):
            break
        tag, typ = struct.unpack(end + "HH", b[e:e + 4])
        if tag in (256, 257):
            got[tag] = struct.unpack(end + ("H" if typ == 3 else "I"),
                                     b[e + 8:e + 10] if typ == 3 else b[e + 8:e + 12])[0]
    return (got[256], got[257]) if len(got) == 2 else None


def _pnm(b: bytes):
    tokens, i = [], 2
    while len(tokens) < 2 and i < len(b):
        c = b[i:i + 1]
        if c == b"#":
            while i < len(b) and b[i:i + 1] not in (b"\n", b"\r"):
                i += 1
        elif c.isspace():
            i += 1
        else:
            j = i
            while j < len(b) and b[j:j + 1].isdigit():
                j += 1
            if j == i:
                return None
            tokens.append(int(b[i:j]))
            i = j
    return tuple(tokens) if len(tokens) == 2 else None


def image_size(head: bytes):
    """``(width, height)`` from an image file's first bytes, or ``None`` (unknown format)."""
    try:
        if head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR":
            return struct.unpack(">II", head[16:24])
        if head[:2] == b"\xff\xd8":
            return _jpeg(head)
        if head[:2] == b"BM":
            w, h = struct.unpack("<ii", head[18:26])
            return abs(w), abs(h)
        if head[:4] in (b"II*\x00", b"MM\x00*"):
            return _tiff(head)
        if head[:2] in (b"P5", b"P6", b"P2", b"P3"):
            return _pnm(head)
    except struct.error:
        return None
    return None


def read_image(path, flags=None):
    """Decode the image file ``path`` with OpenCV (``flags``: default colour, BGR), after
    checking its kind, size and header; :class:`~robobk.errors.RobobkError` (exit 2)
    naming the file otherwise."""
    import cv2
    import numpy as np

    from petri.errors import NetFileError
    from petri.limits import read_bounded

    from ..errors import RobobkError

    p = Path(path)
    try:
        data = read_bounded(p, "an image file", MAX_IMAGE_BYTES)
    except NetFileError as exc:
        raise RobobkError(f"{p}: expected {exc.expected}, found {exc.found}") from None
    size = image_size(data[:_HEAD])
    if size is None:
        raise RobobkError(f"{p}: expected an image whose size its header gives (PNG, JPEG, "
                          "BMP, TIFF, PPM/PGM), found none")
    w, h = size
    if not (0 < w and 0 < h and w * h <= MAX_IMAGE_PIXELS):
        raise RobobkError(f"{p}: expected an image of at most {MAX_IMAGE_PIXELS} pixels "
                          f"(7680 x 4320), found {w} x {h}")
    im = cv2.imdecode(np.frombuffer(data, np.uint8),
                      cv2.IMREAD_COLOR if flags is None else flags)
    if im is None:
        raise RobobkError(f"{p}: not an image OpenCV can read (expected PNG, JPEG, BMP, TIFF...)")
    return im
