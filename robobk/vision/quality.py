"""Is a face's image good enough to place the mouth from? Contrast and noise in its box.

A dark room or a window behind the person leaves the detectors a face they may still find,
but whose landmarks wander (the mesh fits noise; the eye spacing, and with it the depth,
drifts several per cent before the face is lost altogether).  :func:`face_quality` measures
the face's box in the grey image: ``contrast``, the standard deviation of the grey levels
after a Gaussian blur of 2 px (the face's own shading and features), and ``noise``, the
robust spread (1.4826 × the median absolute deviation) of what the blur removed (the
sensor's noise, and the finest detail of the face).  The placement refuses a view whose
contrast is under ``min_face_contrast`` grey levels or whose contrast / noise is under
``min_face_snr`` (``feeding.placement``): the arm pauses (u10) and says why, instead of placing
the mouth from a poor image.

Measured on the rendered face at the detect pose (``robobk.sim.lighting``): even light,
contrast 52, noise 3.3 (snr 16); dim at 0.3 of the light 15.1 / 3.6 (4.3), at 0.2 8.6 / 4.9
(1.7, refused); backlit at 0.3 14.8 / 1.6, at 0.15 8.6 / 1.3 (refused: contrast).

Examples
--------
>>> import numpy as np
>>> flat = np.full((100, 100, 3), 120, np.uint8)
>>> face_quality(flat, (10, 10, 80, 80))
(0.0, 0.0)
>>> ramp = np.repeat(np.linspace(0, 255, 100, dtype=np.uint8)[None, :, None], 100, 0).repeat(3, 2)
>>> c, n = face_quality(ramp, (0, 0, 100, 100))
>>> c > 50 and n < 1
True
"""

from __future__ import annotations

import numpy as np

__all__ = ["face_quality"]


def face_quality(image, box) -> tuple[float, float]:
    """``(contrast, noise)`` in grey levels of ``box`` (x, y, w, h) of RGB ``image``; (0, 0)
    for a box outside the image."""
    import cv2

    x, y, w, h = (int(round(v)) for v in box)
    H, W = image.shape[:2]
    x0, y0, x1, y1 = max(0, x), max(0, y), min(W, x + w), min(H, y + h)
    if x1 - x0 < 4 or y1 - y0 < 4:
        return 0.0, 0.0
    crop = np.ascontiguousarray(image[y0:y1, x0:x1])
    g = (cv2.cvtColor(crop, cv2.COLOR_RGB2GRAY) if crop.ndim == 3 else crop).astype(np.float32)
    smooth = cv2.GaussianBlur(g, (0, 0), 2.0)
    fine = g - smooth
    noise = 1.4826 * float(np.median(np.abs(fine - np.median(fine))))
    return round(float(smooth.std()), 2), round(noise, 2)
