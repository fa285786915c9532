"""The printed parts' data file (``models/parts.yaml``): typed, with ranges.

Loaded through :func:`robobk.config.schema.load_dataclass` like every robot data file: an
unknown key, a wrong type or a value outside its range is a :class:`DataFileError` naming
the file, the line, what was expected and what was found (the CLI exits 2).

>>> p = load_parts()
>>> p.print.bed_mm, p.motors["J2"].model, p.nema17.hole_spacing_mm
((220.0, 220.0, 250.0), '42BYGH47', 31.0)
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

from pydantic import Field

from ..config.schema import load_data_yaml, load_dataclass
from ..errors import DataFileError
from ..kinematics.arm import MODELS_DIR

__all__ = ["Parts", "PARTS_FILE", "load_parts", "model_hash", "where"]

PARTS_FILE = MODELS_DIR / "parts.yaml"

Mm = Annotated[float, Field(gt=0, le=1000.0)]
Grams = Annotated[float, Field(ge=0, le=5000.0)]


@dataclass(frozen=True)
class Print:
    bed_mm: tuple[Annotated[float, Field(ge=50, le=1000)], Annotated[float, Field(ge=50, le=1000)],
                  Annotated[float, Field(ge=50, le=1000)]] = (220.0, 220.0, 250.0)
    tolerance_mm: Annotated[float, Field(ge=0.05, le=0.6)] = 0.2
    wall_mm: Annotated[float, Field(ge=1.2, le=10.0)] = 3.0
    perimeter_mm: Annotated[float, Field(ge=0.4, le=4.0)] = 1.2
    infill: Annotated[float, Field(ge=0.05, le=1.0)] = 0.4
    density_g_cm3: Annotated[float, Field(ge=1.0, le=1.6)] = 1.24
    flow_mm3_s: Annotated[float, Field(ge=1.0, le=40.0)] = 6.0
    layer_mm: Annotated[float, Field(ge=0.05, le=0.4)] = 0.2
    layer_s: Annotated[float, Field(ge=0.0, le=20.0)] = 3.0


@dataclass(frozen=True)
class Fits:
    bearing_press_mm: Annotated[float, Field(ge=-0.3, le=0.3)] = -0.05
    shaft_clearance_mm: Annotated[float, Field(ge=0.0, le=0.6)] = 0.15


@dataclass(frozen=True)
class Geometry:
    base_height_mm: Annotated[float, Field(ge=15, le=100)] = 37.0
    base_size_mm: tuple[Annotated[float, Field(ge=80, le=220)],
                        Annotated[float, Field(ge=80, le=220)]] = (160.0, 140.0)
    column_diameter_mm: Annotated[float, Field(ge=60, le=150)] = 80.0
    shoulder_lateral_mm: Annotated[float, Field(ge=0, le=100)] = 34.0
    link_section_mm: tuple[Annotated[float, Field(ge=10, le=80)],
                           Annotated[float, Field(ge=10, le=80)]] = (25.0, 40.0)
    forearm_section_mm: tuple[Annotated[float, Field(ge=10, le=80)],
                              Annotated[float, Field(ge=10, le=80)]] = (22.0, 30.0)


@dataclass(frozen=True)
class Belt:
    motor_teeth: Annotated[int, Field(ge=10, le=60)] = 15
    joint_teeth: Annotated[int, Field(ge=10, le=150)] = 75
    centre_mm: Annotated[float, Field(ge=30, le=300)] = 100.0


@dataclass(frozen=True)
class Belts:
    pitch_mm: Annotated[float, Field(ge=2.0, le=5.0)] = 3.0
    width_mm: Annotated[float, Field(ge=3.0, le=15.0)] = 9.0
    J1: Belt = field(default_factory=lambda: Belt(15, 90, 82.0))
    J2: Belt = field(default_factory=Belt)
    J3: Belt = field(default_factory=Belt)


@dataclass(frozen=True)
class Motor:
    model: str = ""
    frame_mm: Annotated[float, Field(ge=20, le=60)] = 42.3
    length_mm: Annotated[float, Field(ge=10, le=100)] = 48.0
    mass_g: Grams = 350.0


@dataclass(frozen=True)
class Nema17:
    hole_spacing_mm: Annotated[float, Field(ge=25, le=40)] = 31.0
    boss_diameter_mm: Annotated[float, Field(ge=15, le=30)] = 22.0
    screw_mm: Annotated[float, Field(ge=2, le=5)] = 3.0
    slot_mm: Annotated[float, Field(ge=0, le=10)] = 4.0


@dataclass(frozen=True)
class Bearing:
    model: str = ""
    bore_mm: Mm = 50.0
    od_mm: Mm = 65.0
    width_mm: Mm = 7.0
    mass_g: Grams = 52.0


@dataclass(frozen=True)
class Camera:
    board_mm: tuple[Mm, Mm] = (32.0, 32.0)
    hole_spacing_mm: Mm = 28.0
    lens_holder_mm: Mm = 16.0
    mass_g: Grams = 8.0
    offset_mm: Annotated[float, Field(ge=0, le=100)] = 4.41
    across_mm: Annotated[float, Field(ge=-50, le=50)] = 2.5
    forward_mm: Annotated[float, Field(ge=20, le=150)] = 44.1
    depth_mm: Annotated[float, Field(ge=3, le=40)] = 12.0
    tilt_deg: Annotated[float, Field(ge=0, le=180)] = 88.8


@dataclass(frozen=True)
class LoadCell:
    size_mm: tuple[Mm, Mm, Mm] = (34.0, 6.35, 6.35)
    hole_spacing_mm: Mm = 5.0
    mass_g: Grams = 5.0


@dataclass(frozen=True)
class Spoon:
    handle_mm: tuple[Mm, Mm] = (8.0, 2.0)
    mass_g: Grams = 10.0


@dataclass(frozen=True)
class Parts:
    """The typed content of ``models/parts.yaml``."""

    print: Print = field(default_factory=Print)
    fits: Fits = field(default_factory=Fits)
    geometry: Geometry = field(default_factory=Geometry)
    belts: Belts = field(default_factory=Belts)
    motors: dict[str, Motor] = field(default_factory=dict)
    nema17: Nema17 = field(default_factory=Nema17)
    bearings: dict[str, Bearing] = field(default_factory=dict)
    camera: Camera = field(default_factory=Camera)
    load_cell: LoadCell = field(default_factory=LoadCell)
    spoon: Spoon = field(default_factory=Spoon)
    file: str = ""


def load_parts(path=None) -> Parts:
    """Load and validate the parts file (default ``models/parts.yaml``)."""
    path = Path(path) if path is not None else PARTS_FILE
    doc = load_data_yaml(path)
    if isinstance(doc.data, dict) and "file" in doc.data:
        raise DataFileError(str(path), doc.where(("file",)), "no key file", "file")
    p = load_dataclass(Parts, doc)
    for key, names in (("motors", ("J1", "J2", "J3", "J4")), ("bearings", ("column", "joint"))):
        missing = [n for n in names if n not in getattr(p, key)]
        if missing:
            raise DataFileError(str(path), doc.where((key,)), f"entries {', '.join(names)}",
                                f"no {', '.join(missing)}")
    for name, b in p.bearings.items():
        if not b.bore_mm < b.od_mm:
            raise DataFileError(str(path), doc.where(("bearings", name)),
                                "bore_mm < od_mm", f"bore {b.bore_mm:g}, od {b.od_mm:g}")
    if p.geometry.column_diameter_mm < p.bearings["column"].od_mm + 2 * p.print.wall_mm:
        raise DataFileError(str(path), doc.where(("geometry", "column_diameter_mm")),
                            "a column around its bearing (>= bearing od + 2 walls, "
                            f"{p.bearings['column'].od_mm + 2 * p.print.wall_mm:g} mm)",
                            f"{p.geometry.column_diameter_mm:g} mm")
    out = Parts(**{**p.__dict__, "file": str(path)})
    object.__setattr__(out, "_doc", doc)
    return out


def where(parts, *path) -> str:
    """``line N (a.b.c)`` of a key of the parts file (``key a.b.c`` without its lines)."""
    doc = getattr(parts, "_doc", None)
    line = doc.where(path) if doc is not None else None
    keys = ".".join(str(p) for p in path)
    return f"{line} ({keys})" if line else f"key {keys}"


def model_hash(arm_file, parts_file) -> str:
    """sha256 of the arm and parts files and of this package's code: the cache key."""
    h = hashlib.sha256()
    for f in (arm_file, parts_file, *sorted(Path(__file__).parent.glob("*.py"))):
        h.update(Path(f).read_bytes())
    return h.hexdigest()
