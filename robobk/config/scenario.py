"""The feeding scenario as a typed dataclass, and the Drake scene it names.

``models/scenario.yaml`` says which files make the world (arm data, URDF,
model directives, poses), which scene frames are the bowl and the mouth, how
the spoon approaches the mouth and what the model checks demand.  It loads
through :func:`robobk.config.schema.load_dataclass`, so mistakes are reported with
file, line, expected and found.  The dataclasses are nested so that other
parts (the person's behaviour in simulation) can add sections with defaults.

:func:`add_scene` adds the scene's model directives to a Drake
``MultibodyPlant`` (mapping ``package://robobk`` to ``models/``), and
:func:`scene_frames` returns the world poses of the named frames.

Examples
--------
>>> sc = load_scenario()
>>> sc.frames.mouth
'person::mouth'
>>> round(float(mouth_position(sc)[2]), 3)
0.3
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from ..errors import DataFileError
from ..kinematics.arm import MODELS_DIR
from .schema import load_data_yaml, load_dataclass

__all__ = [
    "Scenario", "Frames", "Feeding", "Checks", "SCENARIO_FILE",
    "load_scenario", "default_scenario", "add_scene", "scene_frames", "frame_pose",
    "mouth_position", "bowl_position", "feeding_points",
]

SCENARIO_FILE = MODELS_DIR / "scenario.yaml"


@dataclass(frozen=True)
class Frames:
    """Scene frames (``model::frame`` as in the model directives)."""

    bowl: str = "bowl::food_surface"
    mouth: str = "person::mouth"
    tool: str = "robobk::Link_tool"


@dataclass(frozen=True)
class Feeding:
    """How the spoon approaches the mouth."""

    # ranges as read from a file (models/scenario.yaml); what only the rest of the bundle can
    # tell (the keep-out, the head's motion, P11's pitch, the verified direction) is checked
    # before a run by robobk.meal.check_stand_off and robobk.config.crosscheck
    stand_off_mm: Annotated[float, Field(ge=0, le=300.0)] = 30.0
    approach_mm: Annotated[float, Field(ge=0, le=300.0)] = 80.0
    # how far the mouth may move towards the waiting spoon, along the approach direction, from
    # where the camera last saw it (the camera on the forearm loses the face in the last few
    # centimetres of the approach, so the hold cannot follow the head): the stand-off covers it
    head_motion_mm: Annotated[float, Field(ge=0, le=100.0)] = 0.0
    approach_direction: tuple[float, float, float] = (-1.0, 0.0, 0.0)
    pitch_deg: Annotated[float, Field(ge=-180.0, le=180.0)] = 0.0
    elbow: Literal["up", "down"] = "up"
    # the straight approach near the face: at most P12's verified 50 mm/s
    linear_speed_mm_s: Annotated[float, Field(gt=0, le=50.0)] = 30.0
    linear_accel_mm_s2: Annotated[float, Field(gt=0, le=2000.0)] = 60.0
    speed_scale: float = 0.5

    def __post_init__(self):
        if self.stand_off_mm < 0 or self.approach_mm < 0 or self.head_motion_mm < 0:
            raise ValueError("stand_off_mm, approach_mm and head_motion_mm must not be negative")
        if np.linalg.norm(self.approach_direction) < 1e-9:
            raise ValueError("approach_direction must not be zero")
        if not 0 < self.speed_scale <= 1:
            raise ValueError("speed_scale must be in (0, 1]")
        if self.linear_speed_mm_s <= 0 or self.linear_accel_mm_s2 <= 0:
            raise ValueError("linear speed and acceleration must be positive")


@dataclass(frozen=True)
class Checks:
    """Thresholds of ``robobk verify-model``."""

    fk_configurations: int = 10000
    fk_tolerance_mm: float = 2.5
    collision_clearance_mm: float = 1.0
    trajectory_samples: int = 60
    workspace_margin_mm: float = 15.0
    payload_N: float = 0.1
    drives_off_factor: float = 1.5

    def __post_init__(self):
        if self.drives_off_factor < 1:
            raise ValueError("drives_off_factor must be at least 1 (the holding torque must "
                             "at least equal the gravity torque)")


@dataclass(frozen=True)
class Scenario:
    """The typed content of ``models/scenario.yaml``; paths are resolved."""

    arm: str = "arm.yaml"
    urdf: str = "robobk.urdf"
    scene: str = "scene.dmd.yaml"
    poses: str = "poses.yaml"
    frames: Frames = field(default_factory=Frames)
    feeding: Feeding = field(default_factory=Feeding)
    checks: Checks = field(default_factory=Checks)
    base_dir: str = ""

    def path(self, name: str) -> Path:
        """Absolute path of one of the files the scenario names."""
        return Path(self.base_dir or MODELS_DIR) / getattr(self, name)


def load_scenario(path=None) -> Scenario:
    """Load ``models/scenario.yaml`` (or ``path``) and check the files it names exist.

    Raises
    ------
    DataFileError
        Naming the file, the line, what was expected and what was found.
    """

    path = Path(path) if path is not None else SCENARIO_FILE
    doc = load_data_yaml(path)
    if isinstance(doc.data, dict) and "base_dir" in doc.data:
        raise DataFileError(str(path), doc.where(("base_dir",)), "no key base_dir",
                            "base_dir (it is set by the loader)")
    sc = load_dataclass(Scenario, doc)
    base = str(path.resolve().parent)
    sc = Scenario(**{**sc.__dict__, "base_dir": base})
    for key in ("arm", "urdf", "scene", "poses"):
        if not sc.path(key).is_file():
            raise DataFileError(str(path), doc.where((key,)), "an existing file",
                                f"{getattr(sc, key)!r} (no such file in {base})")
    # the plants and the kinematics read the package's arm (models/arm.yaml): a scenario naming
    # other arm data would be accepted, then ignored
    for key in ("arm",):
        own, used = sc.path(key), MODELS_DIR / getattr(Scenario, key)
        if own.resolve() != used.resolve() and own.read_bytes() != used.read_bytes():
            raise DataFileError(str(path), f"{doc.where((key,))} ({key})",
                                f"the {key} file the plants read (the content of models/"
                                f"{getattr(Scenario, key)}; another {key} is not supported yet)",
                                f"{getattr(sc, key)!r}, which differs from it")
    return sc


@lru_cache(maxsize=1)
def default_scenario() -> Scenario:
    """``models/scenario.yaml``, loaded once."""
    return load_scenario()


def add_scene(plant, scenario: Scenario | None = None, parser=None):
    """Add the scenario's model directives to ``plant`` (not finalised).

    Returns
    -------
    list
        The ``ModelInstanceInfo`` of every added model.
    """
    from pydrake.multibody.parsing import (LoadModelDirectives, Parser,
                                           ProcessModelDirectives)

    sc = scenario or default_scenario()
    parser = parser or Parser(plant)
    pm = parser.package_map()
    if not pm.Contains("robobk"):
        pm.Add("robobk", sc.base_dir or str(MODELS_DIR))
    directives = LoadModelDirectives(str(sc.path("scene")))
    return ProcessModelDirectives(directives, plant, parser)


def _frame_poses(scenario: Scenario):
    scene = scenario.path("scene")
    names = (scenario.frames.bowl, scenario.frames.mouth)
    stamp = tuple(_mtimes(Path(scenario.base_dir or MODELS_DIR)))
    return _frame_poses_cached(str(scene), scenario.base_dir, names, stamp)


def _mtimes(base: Path):
    for p in sorted(base.rglob("*")):
        if p.suffix in (".yaml", ".sdf", ".urdf"):
            yield (p.name, p.stat().st_mtime_ns)


@lru_cache(maxsize=8)
def _frame_poses_cached(scene: str, base_dir: str, names: tuple, _stamp: tuple):
    from pydrake.multibody.parsing import (LoadModelDirectives, Parser,
                                           ProcessModelDirectives)
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    parser.package_map().Add("robobk", base_dir or str(MODELS_DIR))
    ProcessModelDirectives(LoadModelDirectives(scene), plant, parser)
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    out = {}
    for name in names:
        model, _, frame = name.partition("::")
        try:
            f = plant.GetFrameByName(frame, plant.GetModelInstanceByName(model))
        except RuntimeError:
            raise DataFileError(scene, None, f"a frame {name!r} (named in scenario.frames)",
                                "no such frame") from None
        out[name] = f.CalcPoseInWorld(ctx).GetAsMatrix4()
    return out


def scene_frames(scenario: Scenario | None = None) -> dict[str, np.ndarray]:
    """World poses (4×4) of the scenario's bowl and mouth frames, by name."""
    sc = scenario or default_scenario()
    return {k: v.copy() for k, v in _frame_poses(sc).items()}


def frame_pose(key: str, scenario: Scenario | None = None) -> np.ndarray:
    """World pose (4×4) of ``scenario.frames.<key>`` (``"bowl"`` or ``"mouth"``)."""
    sc = scenario or default_scenario()
    return scene_frames(sc)[getattr(sc.frames, key)]


def mouth_position(scenario: Scenario | None = None) -> np.ndarray:
    """World position (3,) of the mouth point (m)."""
    return frame_pose("mouth", scenario)[:3, 3]


def bowl_position(scenario: Scenario | None = None) -> np.ndarray:
    """World position (3,) of the centre of the food's surface (m)."""
    return frame_pose("bowl", scenario)[:3, 3]


def feeding_points(scenario: Scenario | None = None):
    """``(approach_start, feed)`` spoon positions (m) in front of the mouth."""
    sc = scenario or default_scenario()
    f = sc.feeding
    u = np.asarray(f.approach_direction, dtype=float)
    u = u / np.linalg.norm(u)
    mouth = mouth_position(sc)
    feed = mouth + u * f.stand_off_mm / 1000.0
    start = feed + u * f.approach_mm / 1000.0
    return start, feed
