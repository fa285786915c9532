"""The room's light on the simulated camera's frames: dim, or backlit by a window.

The Drake render is lit evenly.  A real arm also meets a dark room and a person sitting in
front of a window; :func:`relight` turns a rendered frame into what a camera with automatic
exposure shows then (an image model applied to the render's pixels, as a sensor would see
the scene's radiance):

``dim``
    the scene's light times ``level`` (0 < level ≤ 1); the camera's exposure is at its limit
    and its analogue gain amplifies the sensor's read noise: Gaussian noise of
    ``1.5 / level`` grey levels (1.5 in good light), then 8-bit quantisation.
``backlit``
    a bright window behind the person: what the camera sees past the scene (the render's
    background, :data:`BACKGROUND_RGB`) is the window, saturated; the exposure is metered on
    it, so the scene is ``level`` as bright; and the lens's veiling glare adds a haze that
    spreads from the window (the window's share of the image around each pixel, a Gaussian
    of 60 px, times ``160 · (1 − level)`` grey levels), which takes contrast off the face.

The draw is seeded (``seed``): the same frame and seed give the same pixels.  The campaign's
``lighting`` fault (:mod:`robobk.campaign.inject`) and the placement benchmark use it; the
robot only ever sees the pixels.

Examples
--------
>>> import numpy as np
>>> img = np.full((48, 64, 3), 200, np.uint8)
>>> int(relight(img, "dim", 0.25, seed=0).mean().round(-1))
50
>>> img[:, :20] = BACKGROUND_RGB
>>> out = relight(img, "backlit", 0.3, seed=0)
>>> int(out[0, 5, 0]), 60 < int(out[0, 60, 0]) < 200
(255, True)
"""

from __future__ import annotations

import numpy as np

__all__ = ["relight", "LIGHTING_KINDS", "BACKGROUND_RGB"]

LIGHTING_KINDS = ("dim", "backlit")
#: Drake's render background (nothing drawn there): the window of a backlit scene
BACKGROUND_RGB = (204, 229, 255)


def relight(image, kind: str, level: float, seed: int = 0):
    """``image`` (H × W × 3 RGB uint8) under the light ``kind`` at ``level`` (see the notes)."""
    if kind not in LIGHTING_KINDS:
        raise ValueError(f"lighting kind {kind!r}: expected one of {', '.join(LIGHTING_KINDS)}")
    level = float(np.clip(level, 0.01, 1.0))
    rng = np.random.default_rng(int(seed))
    img = np.asarray(image, np.float32) * level
    h, w = img.shape[:2]
    if kind == "dim":
        img += rng.normal(0.0, 1.5 / level, img.shape).astype(np.float32)
    else:
        import cv2

        window = (np.abs(np.asarray(image, np.int16) - BACKGROUND_RGB) <= 2).all(axis=-1)
        share = cv2.GaussianBlur(window.astype(np.float32), (0, 0), 60.0)
        img += (160.0 * (1.0 - level) * share)[..., None]
        img += rng.normal(0.0, 1.5, img.shape).astype(np.float32)
        img[window] = 255.0
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)
