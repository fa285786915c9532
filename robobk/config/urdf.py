"""What the host reads from the arm's URDF itself (Drake reads the rest).

The spoon bowl's size matters on every plant: the speed governor and the stand-off check
treat the whole bowl, not its centre (P12 judges the bowl's nearest point).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["spoon_bowl_reach", "spoon_geometry", "check_spoon_geometry"]


def spoon_bowl_reach(scenario, arm=None) -> float:
    """Farthest point (m) of the spoon bowl's collision boxes from the tool frame's origin.

    Read from the scenario's URDF (the tool link's ``<collision>`` boxes), so the
    governor on any plant, simulated or real, knows how far the bowl's edge leads
    its centre.  ``0.0`` when the tool link has no box.

    >>> round(spoon_bowl_reach(None) * 1000, 1)        # mm, models/robobk.urdf
    23.8
    """
    import xml.etree.ElementTree as ET

    from ..kinematics import default_arm

    arm = arm or default_arm()
    if scenario is None:
        from .scenario import default_scenario
        scenario = default_scenario()
    root = ET.parse(scenario.path("urdf")).getroot()
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    reach = 0.0
    for link in root.iter("link"):
        if link.get("name") != arm.tool_frame:
            continue
        for col in link.iter("collision"):
            box = col.find("geometry/box")
            if box is None:
                continue
            half = 0.5 * np.array(box.get("size").split(), dtype=float)
            origin = col.find("origin")
            xyz = np.array((origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split(),
                           dtype=float)
            r, p, y = np.array((origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split(),
                               dtype=float)
            Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
            Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
            Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
            pts = xyz + (corners * half) @ (Rz @ Ry @ Rx).T
            reach = max(reach, float(np.max(np.linalg.norm(pts, axis=1))))
    return reach


def spoon_geometry(scenario, arm=None) -> tuple[str, float]:
    """``(sha256, reach_m)`` of the safety geometry P12 and the stand-off check use.

    The digest covers, in a canonical form (numbers as floats, so spacing and ``0.040`` vs
    ``0.04`` do not matter), every ``<collision>`` of the tool link (its geometry and origin)
    and the fixed joint that carries it (its origin and parent): the spoon bowl's size and
    where it sits.

    >>> digest, reach = spoon_geometry(None)
    >>> len(digest), round(reach * 1000, 1)
    (64, 23.8)
    """
    import hashlib
    import json
    import xml.etree.ElementTree as ET

    from ..kinematics import default_arm

    arm = arm or default_arm()
    if scenario is None:
        from .scenario import default_scenario
        scenario = default_scenario()
    root = ET.parse(scenario.path("urdf")).getroot()

    def nums(text):
        return [float(x) for x in (text or "").split()]

    def origin(el):
        o = el.find("origin")
        return {"xyz": nums(o.get("xyz", "0 0 0") if o is not None else "0 0 0"),
                "rpy": nums(o.get("rpy", "0 0 0") if o is not None else "0 0 0")}

    canon = {"tool": arm.tool_frame, "collisions": [], "joints": []}
    for link in root.iter("link"):
        if link.get("name") == arm.tool_frame:
            for col in link.iter("collision"):
                geo = [{"shape": g.tag, **{k: nums(v) for k, v in sorted(g.attrib.items())
                                           if k != "filename"},
                        **({"filename": g.get("filename")} if g.get("filename") else {})}
                       for g in (col.find("geometry") if col.find("geometry") is not None else [])]
                canon["collisions"].append({"origin": origin(col), "geometry": geo})
    for joint in root.iter("joint"):
        child = joint.find("child")
        if child is not None and child.get("link") == arm.tool_frame:
            parent = joint.find("parent")
            canon["joints"].append({"type": joint.get("type"), "origin": origin(joint),
                                    "parent": parent.get("link") if parent is not None else None})
    text = json.dumps(canon, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest(), spoon_bowl_reach(scenario, arm)


def check_spoon_geometry(scenario, limits, arm=None, scenario_file=None) -> float:
    """Refuse a URDF whose spoon geometry is not the verified one; returns the bowl's reach.

    ``limits.spoon_geometry_sha256`` and ``limits.spoon_bowl_reach_mm`` (the ``safety``
    section) record the geometry P12, the governor and the stand-off were verified with; a
    changed bowl (1 mm instead of 40) is refused until those figures are re-made.
    """
    from ..errors import DataFileError

    digest, reach = spoon_geometry(scenario, arm)
    if digest != limits.spoon_geometry_sha256 or abs(reach * 1000 - limits.spoon_bowl_reach_mm) > 0.05:
        urdf = scenario.path("urdf") if scenario is not None else "models/robobk.urdf"
        raise DataFileError(str(urdf), f"link {(arm.tool_frame if arm else 'Link_tool')} (collision)",
                            f"the spoon geometry the safety case was verified with (safety."
                            f"spoon_geometry_sha256 {limits.spoon_geometry_sha256[:12]}..., "
                            f"safety.spoon_bowl_reach_mm {limits.spoon_bowl_reach_mm:g} mm)",
                            f"sha256 {digest[:12]}..., a bowl reaching {reach * 1000:.1f} mm",
                            hint="re-verify (P12, the stand-off, the campaign) and record the new "
                                 "figures in the safety section")
    return reach
