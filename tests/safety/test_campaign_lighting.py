"""The campaign's fault ``lighting`` (a dark room, a window behind the person): drawn on pixels
only, injected into the frames the detectors read, and never changing anything but pixels."""

from __future__ import annotations

import numpy as np

from robobk.campaign.inject import FaultyPlant
from robobk.campaign.scenarios import Fault, draw_scenario, fault_kinds_for, missing_faults
from robobk.plants import CameraFrame
from robobk.sim.lighting import BACKGROUND_RGB


def test_lighting_is_drawn_on_pixels_only_both_ways_and_within_its_levels():
    assert "lighting" in fault_kinds_for("drake", "pixels") and "lighting" in missing_faults("drake")
    drawn = [f for i in range(400) for f in draw_scenario(3, i, "drake", "pixels").faults
             if f.kind == "lighting"]
    assert drawn and {f.size > 0 for f in drawn} == {True, False}
    assert all(0.08 <= abs(f.size) <= 0.7 for f in drawn)
    assert not any("lighting" in draw_scenario(3, i).kinds for i in range(100))


class _Camera:
    """Below the layer under test: a plant whose camera shows a lit face-like patch on the
    render's background."""

    def __init__(self):
        self.t = 0.0
        img = np.zeros((120, 160, 3), np.uint8)
        img[:] = BACKGROUND_RGB
        img[30:90, 50:110] = np.linspace(60, 220, 60, dtype=np.uint8)[None, :, None]
        self.image = img

    def now(self):
        return self.t

    def advance(self, dt):
        self.t += dt

    def events(self):
        return []

    def camera_frame(self):
        return CameraFrame(self.t, self.image.copy(), {"mouth_px": (80.0, 60.0)})


def test_the_plant_layer_dims_and_backlights_the_frames_while_the_fault_lasts():
    for size in (0.2, -0.2):
        inner = _Camera()
        plant = FaultyPlant(inner, [Fault("lighting", 1.0, 2.0, size=size)])
        before = plant.camera_frame()
        plant.advance(1.5)
        during = plant.camera_frame()
        plant.advance(2.0)
        after = plant.camera_frame()
        assert np.array_equal(before.image, inner.image) and np.array_equal(after.image, inner.image)
        assert during.truth == before.truth                     # only the pixels change
        face = during.image[30:90, 50:110].astype(float)
        assert face.std() < 0.5 * inner.image[30:90, 50:110].astype(float).std()
        window = during.image[:20, :40]
        if size > 0:
            assert window.mean() < 0.3 * 255                       # a dark room
        else:
            assert (window == 255).all()                           # the window behind, saturated
        assert [i["what"] for i in plant.injected] == ["start", "end"]
