"""Collision checks with Drake's SceneGraph along the named poses and the feeding approach."""

from __future__ import annotations

import numpy as np

from robobk.kinematics import Arm
from robobk.scenario import Scenario

from .check import Check
from .scene import ModelScene
from .trajectories import sample_moves

__all__ = ["check_collisions"]


def _sweep(scene: ModelScene, q, max_d):
    best = (max_d, "", "")
    d_all = np.empty(len(q))
    for k, qk in enumerate(q):
        d = scene.min_distance(qk, max_d)
        d_all[k] = d[0]
        if d[0] < best[0]:
            best = d
    return best, d_all


def check_collisions(sc: Scenario, arm: Arm, poses: dict, tour, approach,
                     scene: ModelScene | None = None) -> tuple[list[Check], dict]:
    """Static poses, the named-pose tour and the feeding approach; plus the mouth distance.

    Returns the checks and the distance profiles for the report's plots.
    """
    scene = scene or ModelScene(sc, arm)
    clear = sc.checks.collision_clearance_mm / 1000
    max_d = 0.05
    out, profiles = [], {}

    rows = {}
    for name, q in poses.items():
        d = scene.min_distance(q, max_d)
        rows[name] = {"distance_mm": d[0] * 1000, "pair": f"{d[1]} / {d[2]}"}
    worst = min(rows, key=lambda k: rows[k]["distance_mm"])
    out.append(Check("collision.poses",
                     f"every named pose is free of self-collision and of the table, bowl and "
                     f"person: smallest clearance {rows[worst]['distance_mm']:.1f} mm "
                     f"({worst}: {rows[worst]['pair']})",
                     rows[worst]["distance_mm"] >= clear * 1000, rows[worst]["distance_mm"],
                     clear * 1000, {"poses": rows}))

    n = sc.checks.trajectory_samples
    for cid, label, moves in (("collision.tour", "the named-pose trajectory", tour),
                              ("collision.feeding", "the feeding approach", approach)):
        t, q, _, _, idx = sample_moves(moves, n)
        best, d_all = _sweep(scene, q, max_d)
        k = int(np.argmin(d_all))
        profiles[cid] = {"t": t, "d": d_all}
        out.append(Check(cid,
                         f"no collision along {label} ({len(moves)} moves, {len(q)} samples): "
                         f"smallest clearance {best[0] * 1000:.1f} mm ({best[1]} / {best[2]}, "
                         f"in {moves[idx[k]][0]})",
                         best[0] >= clear, best[0] * 1000, clear * 1000,
                         {"moves": [m[0] for m in moves]}))

    q_feed = approach[1][1].end
    mouth = sc.frames.mouth
    d_mouth = scene.distance_to_frame_point(q_feed, mouth)
    near = [d for d in scene.distances(q_feed, 0.1) if "person" in d[1] + d[2]]
    spoon_head = min((d for d in near if "spoon" in d[1] + d[2]), default=(0.1, "", ""))
    target = sc.feeding.stand_off_mm
    out.append(Check("feeding.mouth_distance",
                     f"at the feed pose the spoon's centre is {d_mouth * 1000:.1f} mm from the "
                     f"mouth point (stand-off {target:.0f} mm) and the spoon is "
                     f"{spoon_head[0] * 1000:.1f} mm clear of the face",
                     abs(d_mouth * 1000 - target) <= sc.checks.fk_tolerance_mm
                     and spoon_head[0] >= clear,
                     d_mouth * 1000, target,
                     {"spoon_to_face_mm": spoon_head[0] * 1000}))
    return out, profiles
