"""A picture of the assembled printed arm: the parts' triangles placed by Drake's forward
kinematics of the generated URDF (what the model checks see), drawn with matplotlib."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["render_assembly", "link_poses"]


def link_poses(urdf, arm, q_dh) -> dict:
    """World poses (4×4) of every link of ``urdf`` at DH angles ``q_dh``."""
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    model = Parser(plant).AddModels(str(urdf))[0]
    X_WB = RigidTransform(RotationMatrix.MakeZRotation(arm.urdf_base_yaw), arm.urdf_base_xyz)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link", model), X_WB)
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    q = plant.GetPositions(ctx)
    qu = arm.to_urdf(q_dh)
    for i, name in enumerate(arm.urdf_joints):
        q[plant.GetJointByName(name, model).position_start()] = qu[i]
    plant.SetPositions(ctx, q)
    return {plant.get_body(b).name(): plant.EvalBodyPoseInWorld(ctx, plant.get_body(b)).GetAsMatrix4()
            for b in plant.GetBodyIndices(model)}


def render_assembly(arm, parts, layout, parts_list, path, urdf, q_dh=None) -> Path:
    """Draw the parts at ``q_dh`` (default: the arm forward, elbow bent) into ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    q = np.radians([20.0, 60.0, -70.0, 10.0]) if q_dh is None else np.asarray(q_dh)
    poses = link_poses(urdf, arm, q)
    fig = plt.figure(figsize=(7, 7), dpi=110)
    ax = fig.add_subplot(projection="3d")
    colours = {"base_link": "#9aa0a6", "Link_1": "#e8e6df", "Link_2": "#4f8fd6",
               "Link_3": "#f0a030", "Link_4": "#7dc46f"}
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    light = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    for p in parts_list:
        T = poses[p.link]
        m = p.mesh
        v = (m.vertices / 1000.0) @ T[:3, :3].T + T[:3, 3]
        tri = v[m.faces] * 1000.0
        n = m.face_normals @ T[:3, :3].T
        shade = 0.45 + 0.55 * np.clip(n @ light, 0, 1)
        base = np.array(matplotlib.colors.to_rgb(colours.get(p.link, "#cccccc")))
        col = np.clip(base[None, :] * shade[:, None], 0, 1)
        ax.add_collection3d(Poly3DCollection(tri, facecolors=col, edgecolors="none"))
        lo, hi = np.minimum(lo, tri.reshape(-1, 3).min(0)), np.maximum(hi, tri.reshape(-1, 3).max(0))
    import trimesh

    from .model import catalogue_bodies
    for link, _name, _m, _c, _I, geo in catalogue_bodies(parts, layout):
        if geo is None:
            continue
        box = trimesh.creation.box(extents=geo[1])
        box.apply_translation(geo[2])
        T = poses[link]
        v = (box.vertices / 1000.0) @ T[:3, :3].T + T[:3, 3]
        ax.add_collection3d(Poly3DCollection(v[box.faces] * 1000.0, facecolors="#3a3a3e",
                                             edgecolors="none"))
    c, r = (lo + hi) / 2, (hi - lo).max() / 2
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(max(0, c[2] - r), max(0, c[2] - r) + 2 * r)
    ax.set_xlabel("x (mm, towards the person)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.view_init(elev=18, azim=-60)
    ax.set_title("RoboBK printed arm (robobk parts), DH q = "
                 + ", ".join(f"{x:.0f}°" for x in np.degrees(q)))
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path)
    plt.close(fig)
    return path
