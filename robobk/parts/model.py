"""The printed arm as a Drake model: link masses, centres of mass and inertias from the CAD
volumes plus the catalogue parts (motors, bearings, camera board, load cell, spoon), visual
geometry the generated meshes, collision geometry one convex hull per printed part (and a
box per motor, the spoon as in ``models/robobk.urdf``).

:func:`link_inertials` is the one computation of the masses (the URDF is written from it
and the tests compare the URDF with it); :func:`write_model` writes ``robobk.urdf``,
``meshes/*.obj``, ``scene.dmd.yaml`` (the shipped scene with this arm) and ``model.json``
(the figures and the stamp: the sha256 of arm.yaml, parts.yaml and this package's code).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = ["link_inertials", "write_model", "printed_scenario", "LINKS", "PRINTED_DIR"]

LINKS = ["base_link", "Link_1", "Link_2", "Link_3", "Link_4", "Link_tool", "Camera_Link"]
from ..kinematics.arm import MODELS_DIR  # noqa: E402

PRINTED_DIR = MODELS_DIR / "printed"


def _box_I(m, s):
    a, b, c = (x / 1000.0 for x in s)
    return m / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def _ring_I(m, r0, r1, h, axis):
    r0, r1, h = r0 / 1000.0, r1 / 1000.0, h / 1000.0
    ax = m / 2.0 * (r0 * r0 + r1 * r1)
    pe = m / 12.0 * (3 * (r0 * r0 + r1 * r1) + h * h)
    d = [pe, pe, pe]
    d["xyz".index(axis)] = ax
    return np.diag(d)


def catalogue_bodies(parts, layout) -> list:
    """``(link, name, mass_kg, com_m, I_com)`` of every bought part the arm carries."""
    L, P = layout, parts
    out = []
    for j, (link, (a0, a1), c, axis) in L.motor_at.items():
        m = P.motors[j]
        mid = (a0 + a1) / 2
        com = {"x": (mid, c[0], c[1]), "z": (c[0], c[1], mid)}[axis]
        size = [m.frame_mm] * 3
        size["xyz".index(axis)] = m.length_mm
        if j == "J4":
            I = _ring_I(m.mass_g / 1000, 0.0, m.frame_mm / 2, m.length_mm, axis)
        else:
            I = _box_I(m.mass_g / 1000, size)
        out.append((link, f"motor {j} ({m.model})", m.mass_g / 1000, np.array(com) / 1000, I,
                    ("box", size, com)))
    w = P.print.wall_mm
    for link, key, com, axis in (
            ("base_link", "column", (0, 0, L.base_h - w - P.bearings["column"].width_mm / 2), "z"),
            ("Link_1", "joint", (L.shoulder_bearing_x, 0, L.column_h), "x"),
            ("Link_2", "joint", (-P.bearings["joint"].width_mm / 2, 0, L.a2), "x"),
            ("base_link", "idler", L.idler_at, "z")):
        b = P.bearings[key]
        out.append((link, f"bearing {b.model}", b.mass_g / 1000, np.array(com) / 1000,
                    _ring_I(b.mass_g / 1000, b.bore_mm / 2, b.od_mm / 2, b.width_mm, axis), None))
    cam = P.camera
    cs = (cam.board_mm[0], cam.board_mm[1], cam.depth_mm)
    out.append(("Camera_Link", "camera board", cam.mass_g / 1000,
                np.array([0, 0, -cam.depth_mm / 2]) / 1000, _box_I(cam.mass_g / 1000, cs),
                ("box", cs, (0, 0, -cam.depth_mm / 2))))
    lc = P.load_cell
    z0, z1 = L.cell_z
    out.append(("Link_4", "load cell", lc.mass_g / 1000,
                np.array([L.tool_x, 0, (z0 + z1) / 2]) / 1000,
                _box_I(lc.mass_g / 1000, (lc.size_mm[2], lc.size_mm[1], lc.size_mm[0])),
                ("box", (lc.size_mm[2], lc.size_mm[1], lc.size_mm[0]),
                 (L.tool_x, 0, (z0 + z1) / 2))))
    sz = (25.0, 6.0, L.a4 + 20 - z1)
    out.append(("Link_4", "spoon", P.spoon.mass_g / 1000,
                np.array([L.tool_x, 0, (z1 + L.a4 + 20) / 2]) / 1000,
                _box_I(P.spoon.mass_g / 1000, sz), None))
    return out


def _combine(bodies):
    m = sum(b[0] for b in bodies)
    com = sum(b[0] * b[1] for b in bodies) / m
    I = np.zeros((3, 3))
    for mi, ci, Ii in bodies:
        d = ci - com
        I += Ii + mi * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return m, com, I


def link_inertials(parts_list, parts, layout) -> dict:
    """``{link: {"mass", "com", "inertia" (3×3), "bodies": [(name, kg)]}}``, SI units."""
    per = {k: [] for k in LINKS}
    names = {k: [] for k in LINKS}
    for p in parts_list:
        mkg = p.mass_g / 1000.0
        com = np.asarray(p.mesh.center_mass) / 1000.0
        I = np.asarray(p.mesh.moment_inertia) * (mkg / p.mesh.volume) * 1e-6
        per[p.link].append((mkg, com, I))
        names[p.link].append((p.name, mkg))
    for link, name, mkg, com, I, _ in catalogue_bodies(parts, layout):
        per[link].append((mkg, com, I))
        names[link].append((name, mkg))
    out = {}
    for link in LINKS:
        if not per[link]:                  # the tool frame: a point of negligible mass
            per[link].append((1e-6, np.zeros(3), np.eye(3) * 1e-12))
        m, com, I = _combine(per[link])
        out[link] = {"mass": m, "com": com, "inertia": I, "bodies": names[link]}
    return out


def _xyz(v):
    return " ".join(f"{x:.9g}" for x in v)


def _urdf(arm, parts, layout, inertials, mesh_files) -> str:
    L = layout
    mm = 1 / 1000.0
    joints = {
        "Joint_1": ("base_link", "Link_1", (0, 0, L.base_h), "0 0 -1"),
        "Joint_2": ("Link_1", "Link_2", (L.shoulder_x, 0, L.column_h), "-1 0 0"),
        "Joint_3": ("Link_2", "Link_3", (L.elbow_x, 0, L.a2), "-1 0 0"),
        "Joint_4": ("Link_3", "Link_4", (L.wrist_x, 0, L.a3), "-1 0 0"),
    }
    lines = ['<?xml version="1.0" encoding="utf-8"?>',
             "<!-- Generated by `robobk parts` from models/arm.yaml and models/parts.yaml: do not",
             "     edit; masses, centres of mass and inertias are the printed parts' (CAD volume x",
             "     PLA density x fill) plus the catalogue parts'; visual = the parts' meshes,",
             "     collision = one convex hull per printed part, a box per motor. -->",
             '<robot name="robobk" xmlns:drake="http://drake.mit.edu">',
             '  <material name="pla"><color rgba="0.96 0.96 0.95 1"/></material>',
             '  <material name="dark"><color rgba="0.25 0.25 0.27 1"/></material>',
             '  <material name="steel"><color rgba="0.8 0.8 0.85 1"/></material>']
    cat = {}
    for link, name, _m, _c, _I, geo in catalogue_bodies(parts, layout):
        if geo is not None:
            cat.setdefault(link, []).append((name, geo))
    for link in LINKS:
        ine = inertials[link]
        I = ine["inertia"]
        lines += [f'  <link name="{link}">', "    <inertial>",
                  f'      <origin xyz="{_xyz(ine["com"])}" rpy="0 0 0"/>',
                  f'      <mass value="{ine["mass"]:.9g}"/>',
                  f'      <inertia ixx="{I[0, 0]:.9g}" ixy="{I[0, 1]:.9g}" ixz="{I[0, 2]:.9g}" '
                  f'iyy="{I[1, 1]:.9g}" iyz="{I[1, 2]:.9g}" izz="{I[2, 2]:.9g}"/>',
                  "    </inertial>"]
        if link in mesh_files:
            lines += ["    <visual>", f'      <geometry><mesh filename="{mesh_files[link]["visual"]}"'
                      '/></geometry>', '      <material name="pla"/>', "    </visual>"]
            for part, hull in mesh_files[link]["hulls"]:
                lines += [f'    <collision name="{part}_hull">',
                          f'      <geometry><mesh filename="{hull}"><drake:declare_convex/>'
                          "</mesh></geometry>", "    </collision>"]
        for name, (_, size, com) in cat.get(link, []):
            tag = name.split(" (")[0].replace(" ", "_")
            box = f'<box size="{_xyz(np.array(size) * mm)}"/>'
            lines += [f"    <visual>", f'      <origin xyz="{_xyz(np.array(com) * mm)}"/>',
                      f"      <geometry>{box}</geometry>", '      <material name="dark"/>',
                      "    </visual>", f'    <collision name="{tag}_box">',
                      f'      <origin xyz="{_xyz(np.array(com) * mm)}"/>',
                      f"      <geometry>{box}</geometry>", "    </collision>"]
        if link == "Link_4":                # the steel spoon's handle, from the clamp to the bowl
            z0 = L.cell_z[1] - 8
            h = max(L.a4 - 20 - z0, 2.0)
            c = (L.tool_x, 0, z0 + h / 2)
            lines += ['    <collision name="spoon_handle_collision">',
                      f'      <origin xyz="{_xyz(np.array(c) * mm)}"/>',
                      f'      <geometry><box size="{_xyz(np.array((8, 12, h)) * mm)}"/></geometry>',
                      "    </collision>"]
        if link == "Link_tool":             # the spoon bowl, as in robobk.urdf
            lines += ['    <visual><geometry><box size="0.025 0.006 0.040"/></geometry>'
                      '<material name="steel"/></visual>',
                      '    <collision name="spoon_bowl_collision">',
                      '      <geometry><box size="0.025 0.006 0.040"/></geometry>',
                      "    </collision>"]
        lines.append("  </link>")
    for i, (name, (parent, child, xyz, axis)) in enumerate(joints.items()):
        lo, hi = sorted(arm.urdf_sign[i] * np.array([arm.lower[i], arm.upper[i]])
                        + arm.urdf_offset[i])
        lines += [f'  <joint name="{name}" type="revolute">',
                  f'    <origin xyz="{_xyz(np.array(xyz) * mm)}" rpy="0 0 0"/>',
                  f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
                  f'    <axis xyz="{axis}"/>',
                  f'    <limit lower="{lo:.9g}" upper="{hi:.9g}" '
                  f'effort="{arm.torque_capacity[i]:.9g}" velocity="{arm.v_max[i]:.9g}"/>',
                  "  </joint>"]
    tilt = math.radians(parts.camera.tilt_deg)
    lines += ['  <joint name="Joint_tool" type="fixed">',
              f'    <origin xyz="{_xyz(np.array((L.tool_x, 0, L.a4)) * mm)}" rpy="0 0 0"/>',
              '    <parent link="Link_4"/>', '    <child link="Link_tool"/>', "  </joint>",
              '  <joint name="Joint_camera" type="fixed">',
              f'    <origin xyz="{_xyz(np.array(L.camera) * mm)}" rpy="{tilt:.9g} 0 0"/>',
              '    <parent link="Link_3"/>', '    <child link="Camera_Link"/>', "  </joint>",
              "</robot>", ""]
    return "\n".join(lines)


def write_model(arm, parts, parts_list, layout, out_dir, stamp: str, urdf_uri=None) -> dict:
    """Write the printed arm's model into ``out_dir``; returns ``model.json``'s content."""
    import trimesh

    out = Path(out_dir)
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    inertials = link_inertials(parts_list, parts, layout)
    mesh_files = {}
    for link in LINKS:
        mine = [p for p in parts_list if p.link == link]
        if not mine:
            continue
        vis = trimesh.util.concatenate([p.mesh for p in mine])
        vis.apply_scale(0.001)
        vis.export(out / "meshes" / f"{link}.obj")
        hulls = []
        for p in mine:
            h = p.mesh.convex_hull
            h.apply_scale(0.001)
            h.export(out / "meshes" / f"{p.name}_hull.obj")
            hulls.append((p.name, f"meshes/{p.name}_hull.obj"))
        mesh_files[link] = {"visual": f"meshes/{link}.obj", "hulls": hulls}
    (out / "robobk.urdf").write_text(_urdf(arm, parts, layout, inertials, mesh_files))
    scene = (MODELS_DIR / "scene.dmd.yaml").read_text()
    uri = urdf_uri or (out / "robobk.urdf").resolve().as_uri()
    if "package://robobk/robobk.urdf" not in scene:
        from ..errors import DataFileError
        raise DataFileError(str(MODELS_DIR / "scene.dmd.yaml"), None,
                            "the arm added as package://robobk/robobk.urdf", "another file")
    (out / "scene.dmd.yaml").write_text(
        "# Generated by `robobk parts`: models/scene.dmd.yaml with the printed arm.\n"
        + scene.replace("package://robobk/robobk.urdf", uri))
    doc = {"stamp": stamp,
           "links": {k: {"mass_kg": v["mass"], "com_m": v["com"].tolist(),
                         "inertia_kg_m2": v["inertia"].tolist(),
                         "bodies": [[n, m] for n, m in v["bodies"]]}
                     for k, v in inertials.items()},
           "parts": [p.summary() for p in parts_list]}
    (out / "model.json").write_text(json.dumps(doc, indent=1) + "\n")
    return doc


def printed_scenario(model_dir=None):
    """The shipped scenario with the printed arm of ``model_dir`` (default models/printed)."""
    from dataclasses import replace

    from ..config.scenario import default_scenario

    d = Path(model_dir or PRINTED_DIR).resolve()
    return replace(default_scenario(), urdf=str(d / "robobk.urdf"),
                   scene=str(d / "scene.dmd.yaml"))
