"""Build the printed parts: meshes, print orientation, material, mass, print time.

:func:`build_parts` runs CadQuery once per part and returns :class:`Part` records with a
closed triangle mesh (trimesh, mm, link frame); :func:`write_cad` exports STL and STEP.

The material and time model (documented in docs/build.md, "Printed parts"):

* **material**: a slicer lays a solid shell of ``print.perimeter_mm`` under every surface and
  fills the rest at ``print.infill``: ``V_ext = S + infill·(V − S)`` with the shell
  ``S = min(V, A·perimeter)`` (A the surface area, V the solid volume);
* **mass** = PLA's density (``print.density_g_cm3``) × ``V_ext``; the inertia is the solid's
  scaled to that mass (an even fill: the solid shell puts more of the real part's mass at its
  surface, so its inertia is a few per cent larger);
* **print time** = ``V_ext / print.flow_mm3_s`` + layers × ``print.layer_s`` with layers =
  height in the print orientation / ``print.layer_mm``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Part", "build_parts", "write_cad", "print_rotation", "fits_bed"]

MESH_TOL_MM = 0.1            # tessellation: chord tolerance (mm) and angle (rad)
MESH_ANGLE = 0.3


@dataclass
class Part:
    name: str
    link: str
    print_up: str
    mesh: object                     # trimesh.Trimesh, mm, in the link frame
    solid: object = None             # the CadQuery shape (None when loaded from a cache)
    volume_mm3: float = 0.0
    extruded_mm3: float = 0.0
    mass_g: float = 0.0
    print_s: float = 0.0
    print_size_mm: tuple = ()
    extra: dict = field(default_factory=dict)

    def summary(self) -> dict:
        cad = self.extra.get("cad_volume_mm3")
        return {"name": self.name, "link": self.link, "print_up": self.print_up,
                "volume_cm3": round(self.volume_mm3 / 1000, 2),
                "cad_volume_cm3": None if cad is None else round(cad / 1000, 3),
                "extruded_cm3": round(self.extruded_mm3 / 1000, 2),
                "mass_g": round(self.mass_g, 1), "print_min": round(self.print_s / 60, 1),
                "print_size_mm": [round(x, 1) for x in self.print_size_mm],
                "watertight": bool(self.mesh.is_watertight),
                "is_volume": bool(self.mesh.is_volume)}


def print_rotation(up: str) -> np.ndarray:
    """3×3 rotation taking the link-frame axis ``up`` (``"+x"``, ``"-z"``...) to +z."""
    sign = -1.0 if up[0] == "-" else 1.0
    axis = "xyz".index(up[1])
    v = np.zeros(3)
    v[axis] = sign
    z = np.array([0.0, 0.0, 1.0])
    if np.allclose(v, z):
        return np.eye(3)
    if np.allclose(v, -z):
        return np.diag([1.0, -1.0, -1.0])
    k = np.cross(v, z)
    k /= np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + K + K @ K          # a 90-degree turn: sin = 1, 1 - cos = 1


def fits_bed(size, bed) -> bool:
    """A part of ``size`` (x, y, z in print orientation) fits ``bed``, turned on the bed."""
    sx, sy = sorted(size[:2])
    bx, by = sorted(bed[:2])
    return sx <= bx and sy <= by and size[2] <= bed[2]


def _mesh(shape):
    import trimesh

    v, f = shape.tessellate(MESH_TOL_MM, MESH_ANGLE)
    m = trimesh.Trimesh(np.array([p.toTuple() for p in v]), np.asarray(f, dtype=np.int64))
    m.merge_vertices()
    return m


def material(mesh, up, pr) -> dict:
    """The material, mass and time model of the module docstring, for one mesh (mm)."""
    V = float(mesh.volume)
    shell = min(V, float(mesh.area) * pr.perimeter_mm)
    ext = shell + pr.infill * (V - shell)
    pts = mesh.vertices @ print_rotation(up).T
    size = tuple(float(x) for x in pts.max(axis=0) - pts.min(axis=0))
    layers = size[2] / pr.layer_mm
    return {"volume_mm3": V, "extruded_mm3": ext, "mass_g": pr.density_g_cm3 * ext / 1000.0,
            "print_s": ext / pr.flow_mm3_s + layers * pr.layer_s, "print_size_mm": size}


def build_parts(arm, parts, layout=None) -> list[Part]:
    """Every printed part, meshed and measured (CadQuery runs here)."""
    from .geometry import Layout, part_solids

    layout = layout or Layout(arm, parts)
    out = []
    for name, (link, wp, up) in part_solids(arm, parts, layout).items():
        shape = wp.val()
        mesh = _mesh(shape)
        out.append(Part(name, link, up, mesh, shape, **material(mesh, up, parts.print),
                        extra={"cad_volume_mm3": float(shape.Volume())}))
    return out


def write_cad(parts_list, out_dir) -> dict:
    """STL (print orientation, on the bed's origin) and STEP (link frame) of every part."""
    import cadquery as cq
    from pathlib import Path

    out = Path(out_dir)
    (out / "stl").mkdir(parents=True, exist_ok=True)
    (out / "step").mkdir(parents=True, exist_ok=True)
    files = {}
    for p in parts_list:
        m = p.mesh.copy()
        T = np.eye(4)
        T[:3, :3] = print_rotation(p.print_up)
        m.apply_transform(T)
        m.apply_translation(-m.bounds[0])
        stl = out / "stl" / f"{p.name}.stl"
        m.export(stl)
        step = out / "step" / f"{p.name}.step"
        if p.solid is not None:
            cq.exporters.export(cq.Workplane("XY").add(p.solid), str(step))
        files[p.name] = {"stl": str(stl), "step": str(step) if p.solid is not None else None}
    return files
