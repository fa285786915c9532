"""The face search (sweep + IBVS) closed around the Drake plant's camera, from many starts.

:func:`time_to_centre` runs place X4's search (:class:`robobk.vision.servo.FaceSearch`, the
decisions of the feeding action ``search_face``) on rendered frames read by the detectors
(:class:`robobk.vision.perception.CameraPerception`), ticking every ``ibvs_period_s`` and
letting each move finish as the action does, and returns the simulated time until the mouth
was first seen within ``centred_px`` of the image centre. :func:`start_grid` lays the starts
over the sweep's range: joint 1 across the sweep's angles, joint 2 across the angles at which
the camera at ``detect``'s joint 1 has the mouth in its image, each for several places where
the person sits. The simulator's truth only chooses the grid (where the face is in range);
the search itself sees pixels alone.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["time_to_centre", "start_grid", "sweep_summary", "SEATS_M"]

# where the person sits, off the scene's place (m): the scene's own, and the corners of the
# seat range the safety campaign draws from (robobk.campaign.scenarios.draw_scenario)
SEATS_M = ((0.0, 0.0, 0.0), (0.01, 0.02, 0.01), (-0.01, -0.02, -0.01),
           (0.01, -0.02, -0.01), (-0.01, 0.02, 0.01))


def time_to_centre(plant, q0, seat_m=(0.0, 0.0, 0.0), params=None, poses=None, limit_s=15.0):
    """Simulated seconds from ``q0`` until the search has the mouth within ``centred_px``
    (``None``: not within ``limit_s``)."""
    from ..config.poses import load_poses
    from ..feeding.actions import load_feeding_params

    params = params or load_feeding_params()
    poses = poses or load_poses()
    halts, plant.cell_halts = getattr(plant, "cell_halts", False), False
    try:
        return _time_to_centre(plant, q0, seat_m, params, poses, limit_s)
    finally:
        plant.cell_halts = halts


def _time_to_centre(plant, q0, seat_m, params, poses, limit_s):
    # the search alone is timed: the grid's steepest starts (joint 2 near its limit) put the
    # spoon bowl against the camera, where the spoon's load cell would stop the arm (a
    # contact; tests/robobk/test_drake_plant.py), so here the cell does not halt it
    from ..motion import trapezoid
    from ..vision.perception import CameraPerception
    from ..vision.servo import FaceSearch

    arm = plant.arm
    plant.reset(q0=np.asarray(q0, dtype=float))
    plant.person.home = plant.person.home + np.asarray(seat_m, dtype=float)
    plant.refresh_scene()
    perception = CameraPerception(bowl_W=plant.bowl_W, arm=arm)
    search = FaceSearch(params, poses["detect"], arm.lower, arm.upper, perception.camera, arm)
    search.arrived(plant.now())
    scale = float(plant.scenario.feeding.speed_scale)        # free moves, as in the meal
    while plant.now() < limit_s:
        q = np.array(plant.joint_state().q)
        det = perception.face(plant.camera_frame(), q)
        target = search.step(q, None if det is None else det.offset_px, plant.now(),
                             None if det is None else det.position_W)
        if det is not None and search.error_px <= params.centred_px:
            return round(plant.now(), 2)
        if target is not None:
            plant.move(trapezoid(q, target, arm, scale))
            while plant.joint_state().moving:
                plant.advance(plant.options.step_s)
            plant.events()
            search.arrived(plant.now())
            perception.moved()
        plant.advance(params.ibvs_period_s)
    return None


def start_grid(plant, n_j1=9, n_j2=5, seats=SEATS_M, params=None, poses=None):
    """Starts ``(q0, seat_m)`` over the sweep's range: joint 1 evenly across the sweep's angles
    (``n_j1``), joint 2 evenly across the angles where the mouth is in the image (40 px in) at
    ``detect``'s joint 1 (``n_j2``; joint 4 keeps the spoon level), for each seat."""
    from ..config.poses import load_poses
    from ..feeding.actions import load_feeding_params
    from ..vision.camera import load_camera
    from ..vision.perception import expects_face

    params = params or load_feeding_params()
    poses = poses or load_poses()
    camera = load_camera(plant.options.camera_file)
    detect = np.asarray(poses["detect"], dtype=float)
    j1 = np.radians(np.linspace(min(params.sweep_deg), max(params.sweep_deg), n_j1))
    starts = []
    for seat in seats:
        plant.reset(q0=detect)
        mouth = plant.mouth_W + np.asarray(seat, dtype=float)
        seen = [d2 for d2 in np.radians(np.arange(-60.0, 60.5, 0.5))
                if expects_face(camera, detect + np.array([0.0, d2, 0.0, -d2]), mouth,
                                arm=plant.arm)]
        for d2 in np.linspace(min(seen), max(seen), n_j2):
            for d1 in j1:
                starts.append((detect + np.array([d1, d2, 0.0, -d2]), tuple(seat)))
    return starts


def sweep_summary(plant, starts, limit_s=15.0, target_s=5.0) -> dict:
    """Time to centre from each start: the worst, the median, the fraction within ``target_s``."""
    times = [time_to_centre(plant, q0, seat, limit_s=limit_s) for q0, seat in starts]
    ok = [t for t in times if t is not None]
    within = sum(1 for t in ok if t <= target_s)
    rows = [([round(math.degrees(x), 1) for x in q0[:2]], list(seat), t)
            for (q0, seat), t in zip(starts, times)]
    return {"starts": len(starts), "worst_s": max(ok) if len(ok) == len(times) else None,
            "median_s": float(np.median(ok)) if ok else None,
            "fraction_within_s": round(within / max(len(times), 1), 3),
            "never_centred": [r for r in rows if r[2] is None],
            "slowest": sorted((r for r in rows if r[2] is not None), key=lambda r: -r[2])[:5]}
