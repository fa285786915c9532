"""The printed parts as CadQuery solids, in millimetres, each in its link's URDF frame.

URDF frames in the zero configuration (the arm straight up): z along the links, x along the
joint axes of J2..J4 (the URDF's lateral axis), -y forward (where the camera looks).  Every
length comes from ``models/arm.yaml`` (the DH table) or ``models/parts.yaml``; nothing here
is a number of the arm's size, only shapes.  :func:`part_solids` returns
``{name: (link, solid, print_up)}``: ``print_up`` is the link-frame axis that points up on
the print bed (``"+z"``, ``"-x"``...).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Layout", "part_solids", "htd_pitch_diameter"]

HTD_PLD_MM = 0.381          # HTD-3M pitch line differential (pitch circle minus tip circle)


def htd_pitch_diameter(teeth: int, pitch: float) -> float:
    return teeth * pitch / math.pi


class Layout:
    """Where the parts go, in mm, from the arm's DH table and the parts file."""

    def __init__(self, arm, parts):
        from ..errors import DataFileError
        from .spec import where

        g = parts.geometry
        self.motor_at = {}           # joint -> (link, (a0, a1) along axis, centre, axis)
        self.camera = None
        d = np.asarray(arm.d) * 1000.0
        a = np.asarray(arm.a) * 1000.0
        self.base_h = g.base_height_mm
        self.column_h = d[0] - g.base_height_mm          # Joint_1 -> Joint_2 along z
        if self.column_h < 40.0:
            raise DataFileError(parts.file, where(parts, "geometry", "base_height_mm"),
                                f"a base lower than d1 - 40 mm ({d[0] - 40:g} mm)",
                                f"{g.base_height_mm:g} mm")
        self.shoulder_x = -g.shoulder_lateral_mm          # Joint_2 in Link_1 (URDF x)
        self.elbow_x = -(d[1] - g.shoulder_lateral_mm)    # Joint_3 in Link_2
        self.wrist_x = -d[2]                              # Joint_4 in Link_3
        self.tool_x = -d[3]                               # Link_tool in Link_4
        self.a2, self.a3, self.a4 = a[1], a[2], a[3]
        self.wall = parts.print.wall_mm
        self.tol = parts.print.tolerance_mm
        jb = parts.bearings["joint"]
        self.joint_seat = jb.od_mm + parts.fits.bearing_press_mm
        self.joint_boss = jb.od_mm + 2 * self.wall
        self.joint_bw = jb.width_mm
        # J2's and J3's motors behind the column, one above the other, each its belt's centre
        # distance below the shoulder
        self.motor_z, spans = {}, []
        for j in ("J2", "J3"):
            m, c = parts.motors[j], getattr(parts.belts, j).centre_mm
            mz, half = self.column_h - c, m.frame_mm / 2 + self.wall
            if mz < half:
                raise DataFileError(parts.file, where(parts, "belts", j, "centre_mm"),
                                    f"at most {self.column_h - half:g} mm (the motor above the "
                                    "base)", f"{c:g} mm")
            for lo, hi in spans:
                if mz - half < hi and lo < mz + half:
                    raise DataFileError(parts.file, where(parts, "belts", j, "centre_mm"),
                                        "motors J2 and J3 one above the other, not overlapping "
                                        f"(centres {2 * half:g} mm apart at least)", f"{c:g} mm")
            spans.append((mz - half, mz + half))
            self.motor_z[j] = mz


# ----------------------------------------------------------------- primitives
def _cq():
    import cadquery as cq
    return cq


def box(x0, x1, y0, y1, z0, z1):
    cq = _cq()
    return cq.Workplane("XY").box(x1 - x0, y1 - y0, z1 - z0).translate(
        ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2))


def cyl(axis, r, a0, a1, c=(0.0, 0.0)):
    """A cylinder of radius ``r`` along ``axis`` from ``a0`` to ``a1``, centred at ``c``
    in the two other coordinates (in x, y, z order)."""
    cq = _cq()
    plane = {"x": "YZ", "y": "XZ", "z": "XY"}[axis]
    s = cq.Workplane(plane).circle(r).extrude(abs(a1 - a0)).val()
    lo = min(a0, a1)
    if axis == "y":                        # XZ's normal is -y
        s = s.mirror("XZ")
    off = {"x": (lo, c[0], c[1]), "y": (c[0], lo, c[1]), "z": (c[0], c[1], lo)}[axis]
    return cq.Workplane("XY").add(s.translate(cq.Vector(*off)))


def pulley(teeth, pitch, width, bore, axis="z", at=0.0, c=(0.0, 0.0)):
    """An HTD pulley's printed hub: the tip circle with one round groove per tooth."""
    cq = _cq()
    R = htd_pitch_diameter(teeth, pitch) / 2 - HTD_PLD_MM
    g = 0.45 * pitch / 1.5
    pts = []
    for i in range(teeth):
        a0 = 2 * math.pi * i / teeth
        da = g / R
        for k in np.linspace(0.0, math.pi, 5):
            rr, aa = R - g * math.sin(k), a0 - da * math.cos(k)
            pts.append((rr * math.cos(aa), rr * math.sin(aa)))
    body = cq.Workplane("XY").polyline(pts).close().extrude(width)
    body = body.cut(cyl("z", bore / 2, -1, width + 1))
    s = body.val()
    if axis == "x":
        s = s.rotate(cq.Vector(0, 0, 0), cq.Vector(0, 1, 0), 90)
        s = s.translate(cq.Vector(at, c[0], c[1]))
    else:
        s = s.translate(cq.Vector(c[0], c[1], at))
    return cq.Workplane("XY").add(s)


def nema_holes(p, axis, at, c, depth, spacing, boss, screw, tol, slot=0.0):
    """Cut a NEMA pattern (centring boss and four screws on a square) through a plate; with
    ``slot`` > 0 every hole is a slot that long along the plate's second coordinate (the
    belt's direction: the motor slides to tension its belt)."""
    h = spacing / 2
    out = p
    for u, v, r in [(0.0, 0.0, (boss + tol) / 2 + 0.5)] + [(u, v, (screw + tol) / 2)
                                                           for u in (-h, h) for v in (-h, h)]:
        for dv in ((-slot / 2, slot / 2) if slot > 0 else (0.0,)):
            out = out.cut(cyl(axis, r, at - depth, at + depth, (c[0] + u, c[1] + v + dv)))
        if slot > 0:
            a0, a1 = at - depth, at + depth
            lo = (c[0] + u - r, c[1] + v - slot / 2, c[0] + u + r, c[1] + v + slot / 2)
            x0, x1, y0, y1, z0, z1 = {
                "x": (a0, a1, lo[0], lo[2], lo[1], lo[3]),
                "z": (lo[0], lo[2], lo[1], lo[3], a0, a1)}[axis]
            out = out.cut(box(x0, x1, y0, y1, z0, z1))
    return out


# ----------------------------------------------------------------- the parts
def part_solids(arm, parts, layout=None) -> dict:
    """Every printed part: ``{name: (link, cadquery.Workplane, print_up)}``."""
    from ..errors import DataFileError

    L = layout or Layout(arm, parts)
    P, g, b, n17 = parts, parts.geometry, parts.belts, parts.nema17
    w, tol = L.wall, L.tol
    out = {}

    # base plate (base_link): a shell open underneath, the column bearing and J1's motor
    cb = P.bearings["column"]
    pd_motor1 = htd_pitch_diameter(b.J1.motor_teeth, b.pitch_mm)
    m1x = b.J1.centre_mm
    x0 = -g.column_diameter_mm / 2 - w
    x1 = max(m1x + P.motors["J1"].frame_mm / 2 + w, x0 + g.base_size_mm[0])
    y = g.base_size_mm[1] / 2
    base = box(x0, x1, -y, y, 0, L.base_h).cut(box(x0 + w, x1 - w, -y + w, y - w, -1, L.base_h - w))
    seat = cb.od_mm + P.fits.bearing_press_mm
    base = base.union(cyl("z", seat / 2 + w, L.base_h - w - cb.width_mm, L.base_h))
    base = base.cut(cyl("z", seat / 2, L.base_h - w - cb.width_mm - 1, L.base_h - w + 0.01))
    base = base.cut(cyl("z", cb.bore_mm / 2 + 2, 0, L.base_h + 1))
    base = nema_holes(base, "z", L.base_h - w / 2, (m1x, 0.0), w, n17.hole_spacing_mm,
                      n17.boss_diameter_mm, n17.screw_mm, tol)
    out["base"] = ("base_link", base, "-z")
    L.motor_at["J1"] = ("base_link", (L.base_h, L.base_h + P.motors["J1"].length_mm),
                        (m1x, 0.0), "z")
    # motor pulleys are bought (aluminium); J1's belt tensioner: an idler arm on two 683ZZ,
    # hanging under the base's top plate, slotted for its M3 bolt
    idl = P.bearings["idler"]
    th = idl.width_mm + w + 2
    ten = box(0, 40, -6, 6, 0, w).union(cyl("z", idl.od_mm / 2 + w, 0, th, (40, 0)))
    ten = ten.cut(cyl("z", (idl.od_mm + P.fits.bearing_press_mm) / 2, w, th + 1, (40, 0)))
    ten = ten.cut(box(6, 24, -1.7 - tol / 2, 1.7 + tol / 2, -1, w + 1))
    ten = ten.translate((m1x / 2 - 20, y - w - 12, L.base_h - w - th))
    L.idler_at = (m1x / 2 + 20, y - w - 12, L.base_h - w - th + w + idl.width_mm / 2)
    out["belt_tensioner"] = ("base_link", ten, "+z")
    # J1's belt, in the base: the column's pulley on the column's spigot
    pz = -L.base_h + w + 2
    out["column_pulley"] = ("Link_1", pulley(b.J1.joint_teeth, b.pitch_mm, b.width_mm,
                                             cb.bore_mm - 2 * w, "z", pz), "+z")

    # column (Link_1): a tube on the column bearing (its spigot down to the pulley)
    R = g.column_diameter_mm / 2
    col_top = L.column_h - L.joint_boss / 2 - 2
    column = cyl("z", R, 0, col_top).cut(cyl("z", R - w, w, col_top + 1))
    column = column.union(cyl("z", cb.bore_mm / 2 - P.fits.shaft_clearance_mm,
                              pz + b.width_mm - 0.01, 0.01))
    column = column.cut(cyl("z", cb.bore_mm / 2 - w, pz, w + 0.01))
    out["column"] = ("Link_1", column, "+z")
    # the shoulder housing: a cheek outboard of the upper arm carrying J2's bearing, bridged to
    # the column below the arm's swing (the camera passes inboard of the shoulder at home)
    t2, s2 = g.link_section_mm
    cx1 = L.shoulder_x - t2 - 2
    cx0 = cx1 - L.joint_bw - w
    L.shoulder_bearing_x = cx1 - L.joint_bw / 2
    cheek = box(cx0, cx1, -L.joint_boss / 2, L.joint_boss / 2, col_top - 2 * w, L.column_h)
    cheek = cheek.union(cyl("x", L.joint_boss / 2, cx0, cx1, (0, L.column_h)))
    cheek = cheek.union(box(cx0, -R + w, -L.joint_boss / 2, L.joint_boss / 2, col_top - 2 * w,
                            col_top))
    cheek = cheek.cut(cyl("x", L.joint_seat / 2, cx1 - L.joint_bw, cx1 + 1, (0, L.column_h)))
    cheek = cheek.cut(cyl("x", P.bearings["joint"].bore_mm / 2, cx0 - 1, cx1 + 1, (0, L.column_h)))
    out["shoulder_housing"] = ("Link_1", cheek, "-z")
    # J2's pulley outboard of the cheek (on the upper arm's hub through the bearing), J3's
    # compound pulley outboard of that, turning on the shoulder axle
    p2x = cx0 - 2 - b.width_mm
    p3x = p2x - 2 - b.width_mm
    # J2 and J3 motor mounts: plates behind the column (+y), the motors along the joint axis,
    # one above the other, each its belt's centre distance below the shoulder, their pulleys
    # in their belts' planes
    xp = p2x + b.width_mm + 1
    for j in ("J2", "J3"):
        m = P.motors[j]
        mz, half = L.motor_z[j], m.frame_mm / 2 + w
        yc = R + w + m.frame_mm / 2
        plate = box(xp, xp + w, R - 2, R + m.frame_mm + 2 * w, mz - half, mz + half)
        plate = plate.union(box(xp, 0.0, R - 2, R - 2 + w, mz - half, mz + half))
        plate = nema_holes(plate, "x", xp + w / 2, (yc, mz), w, n17.hole_spacing_mm,
                           n17.boss_diameter_mm, n17.screw_mm, tol, slot=n17.slot_mm)
        out[f"{j.lower()}_motor_mount"] = ("Link_1", plate, "+y")
        L.motor_at[j] = ("Link_1", (xp + w, xp + w + m.length_mm), (yc, mz), "x")

    # upper arm (Link_2): shoulder boss, beam, elbow boss with J3's bearing seat
    ux0, ux1 = -t2, 0.0
    jb = P.bearings["joint"]
    upper = box(ux0, ux1, -s2 / 2, s2 / 2, 0, L.a2)
    for z in (0.0, L.a2):
        upper = upper.union(cyl("x", L.joint_boss / 2, ux0, ux1, (0, z)))
    upper = upper.cut(cyl("x", L.joint_seat / 2, ux1 - L.joint_bw, ux1 + 1, (0, L.a2)))
    for z in (0.0, L.a2):
        upper = upper.cut(cyl("x", jb.bore_mm / 2 - w, ux0 - 1, ux1 + 1, (0, z)))
    win = L.a2 - L.joint_boss - 2 * w
    if win > 10:
        upper = upper.cut(box(ux0 - 1, ux1 + 1, -s2 / 2 + w, s2 / 2 - w,
                              L.joint_boss / 2 + w, L.joint_boss / 2 + w + win))
    out["upper_arm"] = ("Link_2", upper, "+x")
    out["shoulder_pulley"] = ("Link_2", pulley(b.J2.joint_teeth, b.pitch_mm, b.width_mm,
                                               jb.bore_mm - 2 * w, "x",
                                               p2x - L.shoulder_x), "+x")
    # J3's compound pulley turns on the shoulder axle, outboard of J2's (driven from the column)
    out["elbow_drive_pulley"] = ("Link_1", pulley(b.J3.joint_teeth, b.pitch_mm, b.width_mm,
                                                  jb.bore_mm - 2 * w, "x",
                                                  p3x, (0, L.column_h)), "+x")

    # forearm (Link_3): elbow boss, beam to the wrist, the 28BYJ-48's ears at the wrist
    t3, s3 = g.forearm_section_mm
    fx0 = -L.elbow_x + 2.0
    fx1 = fx0 + t3
    if fx1 > L.wrist_x - 1.0:
        from .spec import where

        raise DataFileError(parts.file, where(parts, "geometry", "forearm_section_mm"),
                            f"a forearm at most {L.wrist_x - 1 - fx0:g} mm thick (between the "
                            "elbow and the wrist's lateral offset, d3 of arm.yaml)",
                            f"{t3:g} mm")
    fore = box(fx0, fx1, -s3 / 2, s3 / 2, 0, L.a3)
    fore = fore.union(cyl("x", L.joint_boss / 2 - w, fx0, fx1, (0, 0)))
    fore = fore.union(cyl("x", s3 / 2 + w, fx0, fx1, (0, L.a3)))
    fore = fore.cut(cyl("x", 4.0 + P.fits.shaft_clearance_mm, fx0 - 1, fx1 + 1, (0, L.a3)))
    fore = fore.cut(cyl("x", jb.bore_mm / 2 - 2 * w, fx0 - 1, fx1 + 1, (0, 0)))
    for u in (-17.5, 17.5):          # 28BYJ-48: two ears 35 mm apart, shaft 8 mm off centre
        fore = fore.cut(cyl("x", (4.2 + tol) / 2, fx0 - 1, fx1 + 1, (u, L.a3 - 8.0)))
    out["forearm"] = ("Link_3", fore, "+x")
    m4 = P.motors["J4"]
    L.motor_at["J4"] = ("Link_3", (fx0 - m4.length_mm, fx0), (0.0, L.a3 - 8.0), "x")
    out["elbow_pulley"] = ("Link_3", pulley(2 * b.J3.motor_teeth, b.pitch_mm, b.width_mm,
                                            10.0, "x", fx1 + 0.5), "+x")
    # camera mount: a bracket off the forearm's front (-y) holding the board square to the view
    cam = P.camera
    cz, cx = L.a3 - cam.offset_mm, fx0 + t3 / 2 + cam.across_mm
    back = -cam.forward_mm + cam.depth_mm
    br = box(fx0, fx1, back, -s3 / 2 + 0.01, cz - 12, cz + 4)
    bx1 = min(cx + cam.board_mm[0] / 2, L.wrist_x - 1.0)
    pl = box(cx - cam.board_mm[0] / 2, bx1, back - w, back, cz - cam.board_mm[1] / 2, cz + 6)
    lh = cam.lens_holder_mm / 2 + tol
    pl = pl.cut(box(cx - lh, cx + lh, back - w - 1, back + 1, cz - lh, cz + lh))
    hs = cam.hole_spacing_mm / 2
    pl = pl.cut(cyl("y", 1.0 + tol / 2, back - w - 1, back + 1, (cx - hs, cz - hs)))
    out["camera_mount"] = ("Link_3", br.union(pl), "-y")
    L.camera = (cx, -cam.forward_mm, cz)

    # spoon holder (Link_4): a hub on J4's shaft, the load cell's fixed end, and the clamp
    lc, sp = P.load_cell, P.spoon
    hx0, hx1 = 0.5, 0.5 + 12.0
    hub = cyl("x", 9.0, hx0, hx1, (0, 0))
    hub = hub.union(box(hx0, hx1, -lc.size_mm[1] / 2 - w, lc.size_mm[1] / 2 + w, 0, 14.0))
    hub = hub.cut(cyl("x", (5.0 + tol) / 2, hx0 - 1, hx1 + 1, (0, 0)))
    cell_z0 = 8.0
    hub = hub.cut(box(L.tool_x - lc.size_mm[2] / 2 - tol, L.tool_x + lc.size_mm[2] / 2 + tol,
                      -lc.size_mm[1] / 2 - tol, lc.size_mm[1] / 2 + tol, cell_z0, 15.0))
    for k in (0, 1):
        hub = hub.cut(cyl("y", (3.0 + tol) / 2, -20, 20, (L.tool_x, cell_z0 + 2 + k * lc.hole_spacing_mm)))
    out["spoon_holder"] = ("Link_4", hub, "+x")
    cz1 = cell_z0 + lc.size_mm[0]
    L.cell_z = (cell_z0, cz1)
    clamp = box(L.tool_x - 6, L.tool_x + 6, -lc.size_mm[1] / 2 - w, lc.size_mm[1] / 2 + w,
                cz1 - 8, cz1 + 6)
    clamp = clamp.cut(box(L.tool_x - lc.size_mm[2] / 2 - tol, L.tool_x + lc.size_mm[2] / 2 + tol,
                          -lc.size_mm[1] / 2 - tol, lc.size_mm[1] / 2 + tol, cz1 - 9, cz1 - 1))
    clamp = clamp.cut(box(L.tool_x - sp.handle_mm[0] / 2 - tol, L.tool_x + sp.handle_mm[0] / 2 + tol,
                          -sp.handle_mm[1] / 2 - tol, sp.handle_mm[1] / 2 + tol, cz1 - 1, cz1 + 7))
    out["spoon_clamp"] = ("Link_4", clamp, "+z")
    return out
