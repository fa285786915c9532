"""The lens out of focus and a noisy sensor on the simulated camera's frames.

The Drake render is sharp and clean.  A real camera module's fixed-focus lens blurs a face
nearer or farther than its focus, and a cheap sensor's noise grows with its gain (heat, a
long exposure); :func:`defocus` and :func:`sensor_noise` turn a rendered frame into that
(image models on the render's pixels, as :mod:`robobk.sim.lighting` does for the light):

``defocus``
    a Gaussian blur of ``sigma_px`` (the blur circle's spread, in pixels);
``sensor_noise``
    Gaussian noise of ``sigma`` grey levels on every channel, drawn from ``seed`` (the same
    frame and seed give the same pixels), then 8-bit quantisation.

The campaign's ``defocus`` and ``sensor_noise`` faults (:mod:`robobk.campaign.inject`) use
them; the robot only ever sees the pixels.

Examples
--------
>>> import numpy as np
>>> img = np.zeros((40, 40, 3), np.uint8)
>>> img[:, 20:] = 200
>>> out = defocus(img, 3.0)
>>> int(out[20, 10, 0]), 0 < int(out[20, 20, 0]) < 200, int(out[20, 30, 0])
(0, True, 200)
>>> flat = np.full((64, 64, 3), 100, np.uint8)
>>> round(float(sensor_noise(flat, 10.0, seed=1).std()))
10
"""

from __future__ import annotations

import numpy as np

__all__ = ["defocus", "sensor_noise"]


def defocus(image, sigma_px: float):
    """``image`` (H × W × 3 RGB uint8) through a lens out of focus by a blur of ``sigma_px``."""
    import cv2

    if not sigma_px > 0:
        return image
    return cv2.GaussianBlur(np.ascontiguousarray(image), (0, 0), float(sigma_px))


def sensor_noise(image, sigma: float, seed: int = 0):
    """``image`` with Gaussian noise of ``sigma`` grey levels (seeded)."""
    if not sigma > 0:
        return image
    rng = np.random.default_rng(int(seed))
    img = np.array(image, np.float32)            # a copy: the frame itself is not changed
    img += rng.normal(0.0, float(sigma), img.shape).astype(np.float32)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)
