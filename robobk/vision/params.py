"""The vision's settings as data (``models/vision.yaml``), loaded with validation.

Examples
--------
>>> p = load_vision_params()
>>> p.face.detector, p.track.confirm_frames >= 1
('mesh', True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..config.paths import MODELS_DIR
from .face import FaceParams
from .food import FoodParams
from .target import TargetParams
from .tracking import TrackParams

__all__ = ["VisionParams", "load_vision_params", "VISION_FILE"]

VISION_FILE = MODELS_DIR / "vision.yaml"


@dataclass(frozen=True)
class VisionParams:
    face: FaceParams = field(default_factory=FaceParams)
    track: TrackParams = field(default_factory=TrackParams)
    food: FoodParams = field(default_factory=FoodParams)
    target: TargetParams = field(default_factory=TargetParams)
    stale_s: float = 1.0                # a camera whose frames stop this long is lost

    def __post_init__(self):
        if not self.stale_s > 0:
            raise ValueError(f"stale_s must be > 0, found {self.stale_s}")


def load_vision_params(path=None) -> VisionParams:
    """``models/vision.yaml`` (or ``path``), key ``vision``."""
    from ..config.schema import load_dataclass

    return load_dataclass(VisionParams, path or VISION_FILE, ("vision",))
