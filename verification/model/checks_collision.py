"""Collision checks with Drake's SceneGraph along the named poses and the feeding approach.

Along a trajectory the clearance is not only sampled but *certified* between
samples: over an interval of length Δt each joint k moves at most Δq_k =
v_k·Δt, with v_k the move's peak speed of joint k (measured on 1000 samples,
plus 5 %), so no point of the arm moves more than m = Σ_k Δq_k·R_k, where R_k bounds the
distance of any collision geometry beyond joint k from its axis (joint
offsets along the chain plus the geometry's bounding sphere).  The signed
distance of every pair therefore changes by at most m, so with distances d₀
and d₁ at the ends the whole interval keeps at least (d₀ + d₁ − m)/2.  Where
that is below the required clearance the interval is bisected (up to a depth
limit); an interval that cannot be certified fails the check.
"""

from __future__ import annotations

import numpy as np

from robobk.kinematics import Arm
from robobk.config.scenario import Scenario

from .check import Check
from .scene import ModelScene

__all__ = ["check_collisions", "motion_radii", "certified_clearance"]


def _bounding_radius(shape) -> float:
    name = type(shape).__name__
    if name == "Box":
        return 0.5 * float(np.linalg.norm([shape.width(), shape.depth(), shape.height()]))
    if name == "Cylinder":
        return float(np.hypot(shape.radius(), shape.length() / 2))
    if name == "Sphere":
        return float(shape.radius())
    if name in ("Convex", "Mesh"):           # the printed arm's convex pieces (robobk parts)
        hull = shape.GetConvexHull()
        return max(float(np.linalg.norm(hull.vertex(i))) for i in range(hull.num_vertices()))
    raise ValueError(f"no bounding radius for a {name} collision shape")


def motion_radii(scene: ModelScene) -> np.ndarray:
    """R_k (4,): bound on the distance of the arm's collision geometry beyond joint k from
    joint k's axis, over all configurations (m)."""
    plant = scene.plant
    insp = scene.scene_graph.model_inspector()
    parent, offset = {}, {}
    for ji in plant.GetJointIndices(scene.robot):
        j = plant.get_joint(ji)
        c = j.child_body().index()
        parent[c] = j.parent_body().index()
        offset[c] = (np.linalg.norm(j.frame_on_parent().GetFixedPoseInBodyFrame().translation())
                     + np.linalg.norm(j.frame_on_child().GetFixedPoseInBodyFrame().translation()))
    reach = {}
    for bi in plant.GetBodyIndices(scene.robot):
        geoms = plant.GetCollisionGeometriesForBody(plant.get_body(bi))
        reach[bi] = max((np.linalg.norm(insp.GetPoseInFrame(g).translation())
                         + _bounding_radius(insp.GetShape(g)) for g in geoms), default=0.0)
    R = np.zeros(4)
    for k, joint in enumerate(scene.joints):
        top = joint.child_body().index()
        for b in reach:
            chain, x = 0.0, b
            while x != top and x in parent:
                chain += offset[x]
                x = parent[x]
            if x == top:
                R[k] = max(R[k], chain + reach[b])
    return R


def certified_clearance(scene: ModelScene, traj, n: int, clearance: float, R,
                        max_d: float = 0.05, depth: int = 12):
    """Sample ``traj`` ``n`` times and certify the clearance in between (see the module).

    Returns
    -------
    dict
        ``t`` and ``d`` (every evaluated sample, sorted by time), ``min`` (closest pair
        ``(d, A, B)``), ``certified`` (bool), ``evaluations`` (distance queries) and
        ``uncertified`` (time intervals that could not be certified).
    """
    cache = {}

    def dist(t):
        if t not in cache:
            q, _ = traj.sample(t)
            cache[t] = (q, scene.min_distance(q, max_d))
        return cache[t]

    ts = np.linspace(traj.times[0], traj.times[-1], max(n, 2))
    _, qd_dense = traj.sample(np.linspace(traj.times[0], traj.times[-1], 1000))
    v_peak = 1.05 * np.max(np.abs(qd_dense), axis=0)
    stack = [(a, b, 0) for a, b in zip(ts[:-1], ts[1:])]
    bad = []
    while stack:
        a, b, lvl = stack.pop()
        (qa, da), (qb, db) = dist(a), dist(b)
        if min(da[0], db[0]) < clearance:
            bad.append((a, b))
            continue
        m = float(np.sum(np.maximum(np.abs(qb - qa), v_peak * (b - a)) * R))
        if (da[0] + db[0] - m) / 2 >= clearance:
            continue
        if lvl >= depth:
            bad.append((a, b))
            continue
        mid = 0.5 * (a + b)
        stack += [(a, mid, lvl + 1), (mid, b, lvl + 1)]
    t_all = np.array(sorted(cache))
    d_all = np.array([cache[t][1][0] for t in t_all])
    best = min((cache[t][1] for t in t_all), key=lambda x: x[0])
    return {"t": t_all, "d": d_all, "min": best, "certified": not bad,
            "evaluations": len(cache), "uncertified": bad}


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
    R = motion_radii(scene)
    for cid, label, moves in (("collision.tour", "the named-pose trajectory", tour),
                              ("collision.feeding", "the feeding approach", approach)):
        t0, ts, ds, evals, best, where, certified, unc = 0.0, [], [], 0, None, "", True, 0
        for name, traj in moves:
            r = certified_clearance(scene, traj, n, clear, R, max_d)
            ts.append(r["t"] - traj.times[0] + t0)
            ds.append(r["d"])
            t0 += traj.duration
            evals += r["evaluations"]
            certified &= r["certified"]
            unc += len(r["uncertified"])
            if best is None or r["min"][0] < best[0]:
                best, where = r["min"], name
        profiles[cid] = {"t": np.concatenate(ts), "d": np.concatenate(ds)}
        out.append(Check(cid,
                         f"no collision along {label} ({len(moves)} moves): smallest sampled "
                         f"clearance {best[0] * 1000:.1f} mm ({best[1]} / {best[2]}, in {where}); "
                         f"clearance ≥ {clear * 1000:.1f} mm certified between samples "
                         f"(Lipschitz bound, {evals} distance queries"
                         + (f", {unc} interval(s) NOT certified)" if unc else ")"),
                         bool(best[0] >= clear and certified), best[0] * 1000, clear * 1000,
                         {"moves": [m[0] for m in moves], "evaluations": evals,
                          "uncertified_intervals": unc, "motion_radii_m": R.tolist()}))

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
