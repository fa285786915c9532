"""The campaign's image faults ``defocus`` (the lens out of focus) and ``sensor_noise`` (a noisy
sensor): drawn on pixels only, within their sizes, injected into the frames the detectors read
while they last, and never changing anything but pixels; under either, the mouth is placed
within the placement's bound or the approach does not start."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.campaign.inject import FaultyPlant
from robobk.campaign.scenarios import Fault, draw_scenario, fault_kinds_for, missing_faults

from ..robobk.test_vision_lookalike import place_through, scene  # noqa: F401 (a fixture)
from .test_campaign_lighting import _Camera


@pytest.mark.parametrize("kind, lo, hi", [("defocus", 1.0, 6.0), ("sensor_noise", 4.0, 30.0)])
def test_an_image_fault_is_drawn_on_pixels_only_within_its_size(kind, lo, hi):
    assert kind in fault_kinds_for("drake", "pixels") and kind in missing_faults("drake")
    drawn = [f for i in range(400) for f in draw_scenario(4, i, "drake", "pixels").faults
             if f.kind == kind]
    assert drawn and all(lo <= f.size <= hi for f in drawn)
    assert {f.duration_s is None for f in drawn} == {True, False}


def _fine(img):
    """The image's finest detail: the mean absolute difference of neighbouring pixels."""
    g = img.astype(float).mean(axis=2)
    return float(np.abs(np.diff(g, axis=1)).mean())


def test_the_plant_layer_blurs_and_adds_noise_while_the_fault_lasts():
    for kind, size in (("defocus", 3.0), ("sensor_noise", 12.0)):
        inner = _Camera()                                       # and fine detail below
        inner.image[60:] = np.random.default_rng(0).integers(0, 255, inner.image[60:].shape)
        plant = FaultyPlant(inner, [Fault(kind, 1.0, 2.0, size=size)])
        before = plant.camera_frame()
        plant.advance(1.5)
        during = plant.camera_frame()
        again = plant.camera_frame().image
        plant.advance(2.0)
        after = plant.camera_frame()
        assert np.array_equal(before.image, inner.image) and np.array_equal(after.image, inner.image)
        assert during.truth == before.truth                     # only the pixels change
        flat = during.image[:20, :40].astype(float).std(axis=(0, 1))   # the background
        if kind == "defocus":
            assert _fine(during.image[60:]) < 0.5 * _fine(inner.image[60:])
            assert flat.max() < 1.0
        else:
            assert flat[0] == pytest.approx(size, rel=0.2)   # red, 204: nowhere near clipping
            assert np.array_equal(again, during.image)               # seeded by the frame's time


@pytest.mark.parametrize("kind, size", [("defocus", 5.0), ("sensor_noise", 16.0),
                                        ("sensor_noise", 30.0)])
def test_under_an_image_fault_the_mouth_is_placed_within_the_bound_or_not_at_all(scene, kind, size):
    """Measured at the detect pose (docs/vision.md): a blur of 5 px placed the mouth 5.0 mm
    short, noise of 16 grey levels 7.6 mm short; noise of 30 is refused by the image gate
    (contrast / noise 2.6, at least 3)."""
    from robobk.campaign.inject import _with_optics

    out, truth, u = place_through(scene, lambda f: _with_optics(f, kind, size), held_through=True)
    if size >= 30.0:
        assert not out.ok and "too poor" in out.reason, out.reason
        return
    assert out.ok, out.reason
    assert -1000.0 * float((out.point - truth) @ u) <= scene[2].placement_error_mm
