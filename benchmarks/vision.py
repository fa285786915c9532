"""Benchmarks of the arm camera's vision (for ``make bench``).

:func:`bench_vision` returns measured figures against the issue's targets:

* face + mouth landmarks (BlazeFace + face mesh, OpenCV DNN, one thread) on
  640 × 480 frames of the simulated camera: frames/s while tracking (the
  steady state of a face search) and with BlazeFace on every frame
  (target ≥ 60);
* on real photographs shipped with scikit-image: the 200 images of its
  ``lfw_subset`` (100 faces from Labeled Faces in the Wild, 100 non-faces,
  25 × 25 px, shown at 128 px in a 320 px frame) plus ``astronaut`` and
  ``camera`` (faces) and ``chelsea``, ``coffee``, ``rocket``, ``horse``,
  ``coins`` (no face): precision (≥ 0.95) and recall (≥ 0.9); the mouth on
  ``astronaut`` (labelled by hand) within 0.15 face widths;
* closed loop in simulation: the IBVS of the face search centres the
  rendered face within 20 px, from a grid of starts over the sweep's range
  (joint 1 × joint 2 × where the person sits, 225 starts), in simulated
  seconds: the worst (target ≤ 5 s) and the fraction within 5 s; mouth error
  (median ≤ 5 px) and distance error (median ≤ 10 %) with the face 0.2–0.6 m
  from the camera;
* rendering one 640 × 480 frame of the scene (target ≤ 25 ms): the median of
  40 frames, its 10th and 90th percentiles, the renderer and the load, and the
  same for Drake's VTK engine beside it;
* a 3-bite meal with the camera and the detectors in the loop: × real time
  (target ≥ 2).

Run ``python -m benchmarks.vision [--quick]``; it prints one JSON object.
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import time

import numpy as np

__all__ = ["bench_vision", "TARGETS"]

TARGETS = {"face_mouth_fps_tracking": 60.0, "precision": 0.95, "recall": 0.9,
           "astronaut_mouth_error_face_widths": 0.15, "ibvs_worst_time_to_centre_s": 5.0,
           "ibvs_fraction_within_5s": 1.0,
           "mouth_error_px_median": 5.0, "distance_error_rel_median": 0.10,
           "render_ms_median": 25.0, "meal_3_bites_camera_x_real_time": 2.0}

ASTRONAUT_MOUTH = (222.5, 145.0)


def _rendered_frames(n=8, renderer="auto"):
    from robobk.config.poses import load_poses
    from robobk.plants.drake import DrakePlant, DrakePlantOptions

    poses = load_poses()
    plant = DrakePlant(q0=poses["detect"], options=DrakePlantOptions(renderer=renderer))
    plant.camera_frame()                        # the renderer's first frame builds its pipeline
    frames, times = [], []
    rng = np.random.default_rng(0)
    for _ in range(n):
        plant.reset(q0=poses["detect"] + np.radians(np.r_[rng.uniform(-6, 6, 2), 0.0, 0.0]))
        t0, c0 = time.perf_counter(), time.process_time()
        frames.append(plant.camera_frame())
        times.append((time.perf_counter() - t0, time.process_time() - c0))
    return plant, frames, times


def _render_elsewhere(renderer: str, n: int) -> dict:
    """:func:`render_figures` of ``n`` frames rendered by ``renderer`` in a new Python process."""
    import subprocess

    code = ("import json, sys; from benchmarks.vision import _rendered_frames, render_figures; "
            "p, _, t = _rendered_frames(int(sys.argv[2]), sys.argv[1]); "
            "print(json.dumps(render_figures(t, p.renderer)))")
    r = subprocess.run([sys.executable, "-c", code, renderer, str(n)], capture_output=True,
                       text=True, timeout=900)
    if r.returncode != 0:
        return {"error": r.stderr.strip().splitlines()[-1] if r.stderr.strip() else r.returncode}
    return json.loads(r.stdout.strip().splitlines()[-1])


def render_figures(times, renderer) -> dict:
    """One frame's render (ms): the median and its spread (10th/90th percentiles) of the wall
    time, the median of the CPU time of all the process's threads (the rasteriser's included:
    what the load does not change much), the renderer, the load average."""
    import os

    ms = 1000 * np.asarray(times)
    wall, cpu = ms[:, 0], ms[:, 1]
    return {"median": round(float(np.median(wall)), 1), "p10": round(float(np.percentile(wall, 10)), 1),
            "p90": round(float(np.percentile(wall, 90)), 1),
            "cpu_median": round(float(np.median(cpu)), 1), "frames": len(ms),
            "renderer": renderer, "load_1min": round(os.getloadavg()[0], 2)}


def bench_speed(frames, seconds=2.0) -> dict:
    import cv2

    from robobk.vision.face import FaceParams, MeshFaceDetector

    cv2.setNumThreads(1)
    out = {}
    for track in (True, False):
        det = MeshFaceDetector(FaceParams(track=track))
        for f in frames[:2]:
            det.detect(f.image)
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            det.detect(frames[n % len(frames)].image, fx=320.0)
            n += 1
        out["tracking" if track else "detecting"] = round(n / (time.perf_counter() - t0), 1)
    return out


def _photos():
    import cv2
    from skimage import data

    pos, neg = [], []
    lfw = data.lfw_subset()
    for i, im in enumerate(lfw):
        g = cv2.resize((im * 255).astype(np.uint8), (128, 128), interpolation=cv2.INTER_CUBIC)
        c = np.full((320, 320), 128, np.uint8)
        c[96:224, 96:224] = g
        (pos if i < 100 else neg).append((f"lfw_subset[{i}]", np.dstack([c] * 3)))
    for name in ("astronaut", "camera"):
        im = getattr(data, name)()
        pos.append((name, np.dstack([im] * 3) if im.ndim == 2 else im[:, :, :3]))
    for name in ("chelsea", "coffee", "rocket", "horse", "coins"):
        im = getattr(data, name)()
        im = (im.astype(np.uint8) * 255) if im.dtype == bool else im
        neg.append((name, np.dstack([im] * 3) if im.ndim == 2 else im[:, :, :3]))
    return pos, neg


def bench_photos() -> dict:
    from robobk.vision.face import FaceParams, MeshFaceDetector

    det = MeshFaceDetector(FaceParams(track=False))
    pos, neg = _photos()
    tp = sum(bool(det.detect(im)) for _, im in pos)
    fp_names = [n for n, im in neg if det.detect(im)]
    fp = len(fp_names)
    astro = dict(pos)["astronaut"]
    f = det.detect(astro)[0]
    return {"positives": len(pos), "negatives": len(neg), "true_positives": tp,
            "false_positives": fp, "false_positive_images": fp_names,
            "precision": round(tp / max(tp + fp, 1), 3), "recall": round(tp / len(pos), 3),
            "astronaut_mouth_error_face_widths": round(math.dist(f.mouth, ASTRONAUT_MOUTH) / f.box[2], 3)}


def bench_ibvs(plant, n_j1=9, n_j2=5, seats=None) -> dict:
    """Simulated time for the face search (sweep, then IBVS) to bring the mouth within 20 px,
    from a grid of starts over the sweep's range (robobk.sim.face_search.start_grid): joint 1
    across the sweep's angles, joint 2 across the angles where the mouth is in the image, for
    the scene's seat and the corners of the campaign's seat range."""
    from robobk.sim.face_search import SEATS_M, start_grid, sweep_summary

    starts = start_grid(plant, n_j1, n_j2, SEATS_M if seats is None else seats)
    r = sweep_summary(plant, starts)
    r["grid"] = {"j1": n_j1, "j2": n_j2, "seats": len(SEATS_M if seats is None else seats)}
    return r


def bench_accuracy(plant, distances=(0.2, 0.3, 0.4, 0.5, 0.6)) -> dict:
    """Mouth pixel and distance errors with the face moved 0.2–0.6 m from the camera."""
    from robobk.config.poses import load_poses
    from robobk.vision.face import FaceParams, MeshFaceDetector
    from robobk.vision.camera import load_camera
    from robobk.vision.perception import mouth_point

    poses, cam = load_poses(), load_camera()
    det = MeshFaceDetector(FaceParams(track=False))
    q = poses["detect"]
    plant.reset(q0=q)
    home = plant.person.home.copy()
    px, rel, rows = [], [], []
    for d in distances:
        base = plant.camera_frame().truth["mouth_distance_m"]
        for dy in (-0.02, 0.0, 0.02):
            plant.person.home = home + np.array([d - base, dy, 0.0])
            plant.refresh_scene()
            f = plant.camera_frame()
            faces = det.detect(f.image, fx=cam.fx)
            if not faces or not f.truth["mouth_visible"]:
                rows.append((d, None))
                continue
            e = math.dist(faces[0].mouth, f.truth["mouth_px"])
            _, depth = mouth_point(cam, q, faces[0])
            r = abs(depth - f.truth["mouth_distance_m"]) / f.truth["mouth_distance_m"]
            px.append(e)
            rel.append(r)
            rows.append((round(f.truth["mouth_distance_m"], 3), round(e, 2), round(r, 3)))
        plant.person.home = home
        plant.refresh_scene()
    return {"mouth_error_px_median": round(statistics.median(px), 2) if px else None,
            "distance_error_rel_median": round(statistics.median(rel), 3) if rel else None,
            "found": len(px), "frames": len(rows), "per_frame": rows}


def _placements(plant, params):
    """The placed mouth's depth error (mm) per frame at the detect pose ±5°/±3°
    (J1/J2) for the scene's seat and the seat range's corners, with the detector's ``params``;
    + = the mouth placed beyond the truth, away from the spoon."""
    from robobk.config.poses import load_poses
    from robobk.sim.face_search import SEATS_M
    from robobk.vision.camera import load_camera
    from robobk.vision.face import MeshFaceDetector
    from robobk.vision.perception import mouth_point

    poses, cam = load_poses(), load_camera()
    det = MeshFaceDetector(params)
    u = np.asarray(plant.scenario.feeding.approach_direction, float)
    u = u / np.linalg.norm(u)
    rows = []
    for seat in SEATS_M:
        for d1, d2 in ((0, 0), (5, 3), (-5, -3)):
            q = poses["detect"] + np.radians([d1, d2, 0.0, -d2])
            plant.reset(q0=q)
            plant.person.home = plant.person.home + np.asarray(seat)
            plant.refresh_scene()
            f = plant.camera_frame()
            faces = det.detect(f.image, fx=cam.fx)
            if faces:
                p, _ = mouth_point(cam, q, faces[0])
                rows.append(-1000 * float(np.dot(np.asarray(p) - f.truth["mouth_W"], u)))
    return rows


def _spread(deep) -> dict:
    return {"median": round(statistics.median(deep), 1), "min": round(min(deep), 1),
            "max": round(max(deep), 1), "frames": len(deep)}


def bench_depth_bias(plant) -> dict:
    """How deep the placed mouth sits (mm, along the approach, + = beyond the truth, away from
    the spoon), and what that leaves of the pre-run check's margin to P12's keep-out.

    Measured with the nominal eye spacing (``eye_distance_m``), and again with the spacing
    that puts the median frame at the truth (``own_*``: the best a per-person setting can do;
    found by one secant step, the placed depth being nearly linear in the spacing).  ``margin_mm`` is the stand-off less what the pre-run check sums (keep-out,
    the bowl's corner, the head's motion), from the data files; ``*_margin_left_mm`` is that
    less the deepest frame (negative: the bowl can come inside the sphere).
    """
    from dataclasses import replace

    from robobk.config.urdf import spoon_bowl_reach
    from robobk.safety import load_safety_limits
    from robobk.vision.face import FaceParams

    nominal = FaceParams(track=False)
    rows = _placements(plant, nominal)
    e0, b0 = nominal.eye_distance_m, statistics.median(rows)
    e1 = 0.95 * e0
    b1 = statistics.median(_placements(plant, replace(nominal, eye_distance_m=e1)))
    own_m = e0 - b0 * (e1 - e0) / (b1 - b0) if b1 != b0 else e0
    own = _placements(plant, replace(nominal, eye_distance_m=own_m))
    sc = plant.scenario
    f = sc.feeding
    margin = (f.stand_off_mm - 1000 * load_safety_limits().keepout_m
              - 1000 * spoon_bowl_reach(sc) - f.head_motion_mm)
    out = {**_spread(rows), "margin_mm": round(margin, 1),
           "eye_distance_mm": round(1000 * nominal.eye_distance_m, 1),
           "own_eye_distance_mm": round(1000 * own_m, 1)}
    out["margin_left_mm"] = round(margin - out["max"], 1)
    own_spread = _spread(own)
    out.update({f"own_{k}": v for k, v in own_spread.items() if k != "frames"})
    out["own_margin_left_mm"] = round(margin - own_spread["max"], 1)
    return out


#: the benchmark's light: even for half the samples, else a dark room or a window behind the
#: person (robobk.sim.lighting) at a level drawn from this range (below ~0.25 the placement's
#: image gate refuses); the head turned up to this many degrees either way
LIGHT_LEVELS = (0.15, 1.0)
HEAD_YAW_DEG = 15.0


def placement_samples(plant, n: int, seed: int = 0, sway_m: float | None = None,
                      lighting: bool = True, head_yaw_deg: float = HEAD_YAW_DEG,
                      eye_scale: float = 1.0) -> list[dict]:
    """``n`` placements of the mouth as the face search makes them (robobk.feeding.actions,
    ``SearchFace``): a view centred, then joint 1 turned + and − ``parallax_deg``
    and back, each view taken when the governed move would have ended, the head swaying
    meanwhile.  Over the
    campaign's variations: the seat (±10/±20/±10 mm), the head's sway (amplitude 0–2 mm, 0–6 mm
    for one person in six, as the campaign's "moving" person; a random phase), where the
    centring left the camera (the mouth within ``centred_px`` of the image centre), the head
    turned about the vertical (±``head_yaw_deg``, the face still in view), and the light
    (``lighting``: :data:`LIGHT_LEVELS`, dim or backlit, for half the samples).  Each row: the
    error along the approach (mm, + = the
    mouth placed beyond the truth, away from the spoon) of the eye-spacing cue alone (``mono``),
    the triangulation alone (``tri``) and the two fused (``fused``), and ``refused`` (the
    reason the approach would not start, or ``""``).  Four rendered frames a row.
    ``eye_scale``: the detector assumes this times the nominal eye spacing (a person whose
    eyes are ``1 / eye_scale`` of it apart; above 1 the eye-spacing cue reads deep)."""
    from dataclasses import replace

    from robobk.config.poses import load_poses
    from robobk.feeding.actions import Meal, load_feeding_params
    from robobk.motion import trapezoid
    from robobk.sim.lighting import relight
    from robobk.sim.person import HeadMotion
    from robobk.vision.camera import camera_pose
    from robobk.vision.perception import CameraPerception, mouth_point
    from robobk.vision.servo import image_jacobian
    from robobk.vision.triangulate import MouthPlacer, project_W

    from robobk.vision.params import load_vision_params
    from robobk.vision.pipeline import Vision

    poses, params = load_poses(), load_feeding_params()
    pp = params.placement
    vp = load_vision_params()
    vp = replace(vp, face=replace(vp.face, eye_distance_m=vp.face.eye_distance_m * eye_scale))
    per = CameraPerception(vision=Vision(params=vp, arm=plant.arm), arm=plant.arm)
    meal = Meal(bites=1, poses=poses, scenario=plant.scenario, params=params, arm=plant.arm,
                perception=per)
    u = np.asarray(plant.scenario.feeding.approach_direction, float)
    u = u / np.linalg.norm(u)
    rng = np.random.default_rng(seed)
    rows = []
    cam = per.camera
    for _ in range(n):
        seat = rng.uniform([-0.01, -0.02, -0.01], [0.01, 0.02, 0.01])
        amp = rng.uniform(0.0, 0.006 if rng.random() < 1 / 6 else 0.002)
        amp = amp if sway_m is None else sway_m
        script = replace(plant.person.script, head_motion=HeadMotion(
            amplitude_m=(amp,) * 3, period_s=plant.person.script.head_motion.period_s))
        t = float(rng.uniform(0.0, 60.0))
        yaw = float(rng.uniform(-head_yaw_deg, head_yaw_deg))
        light = None
        if lighting and rng.random() < 0.5:
            light = ("dim" if rng.random() < 0.5 else "backlit", float(rng.uniform(*LIGHT_LEVELS)))
        plant.reset(q0=poses["detect"], person=script)
        plant.person.home = plant.person.home + seat
        if yaw:
            plant.person._turn = (-1.0, None, math.radians(yaw))   # turned before the views
        plant.t = t
        # where the centring left the camera: the mouth within centred_px of the image centre
        # (the scene is set up from the simulator's truth; the placement never reads it)
        aim = np.array([cam.cx, cam.cy]) + params.centred_px * math.sqrt(rng.random()) * \
            np.array([math.cos(a := rng.uniform(0, 2 * math.pi)), math.sin(a)])
        q_c = np.array(poses["detect"], float)
        for _ in range(4):
            m_W = plant.person.mouth(t)
            e = aim - project_W(cam, camera_pose(q_c, cam, plant.arm), m_W)
            dq = np.linalg.solve(image_jacobian(cam, q_c, m_W, plant.arm), e)
            q_c += [dq[0], dq[1], 0.0, -dq[1]]
        d = math.radians(pp.parallax_deg)
        stops = [q_c, q_c + [d, 0, 0, 0], q_c - [d, 0, 0, 0], q_c]
        near, row = None, {"refused": "", "amp_mm": round(1000 * amp, 2), "tries": 0,
                           "yaw_deg": round(yaw, 1), "light": None if light is None else
                           f"{light[0]} {light[1]:.2f}"}
        meal.mouth = None
        for attempt in range(1 + pp.retries):
            placer = MouthPlacer(cam, pp)
            for i, q in enumerate(stops):
                if i:
                    t += meal.govern(trapezoid(stops[i - 1], q, meal.arm, meal.scale)).duration
                t += params.ibvs_period_s / 2 if i or attempt else 0.0
                plant.q, plant.t = np.array(q, float), t
                plant.refresh_scene()
                per.moved()
                frame = plant.camera_frame()
                if light is not None:
                    frame = replace(frame, image=relight(frame.image, *light, seed=int(1e3 * t)))
                truth = frame.truth["mouth_W"]          # the placement is the last view's
                if near is None:
                    faces = [f for f in per.vision.faces(frame) if f.eyes is not None]
                    if not faces:
                        break
                    near, _ = mouth_point(cam, q, faces[0], plant.arm)
                    meal.mouth = near
                view = per.view(frame, q, near)
                if view is not None:
                    placer.add(*view)
            if near is None:
                row["refused"] = "no face in the centred view"
                break
            if attempt == 0:
                first = placer.views[0][2] if placer.views else None
                row["mono"] = None if first is None else \
                    round(-1000 * float((first[0] - truth) @ u), 2)
            out = placer.place(u, params.placement_error_mm / 1000.0)
            deep = lambda p: None if p is None else round(-1000 * float((p - truth) @ u), 2)  # noqa: E731
            row.update(tri=deep(out.triangulated), fused=deep(out.point), refused=out.reason,
                       residual_px=out.residual_px, sigma_mm=out.sigma_mm,
                       mahalanobis=out.mahalanobis, tries=attempt + 1)
            if out.ok:
                break
        rows.append(row)
    return rows


def _p99(xs):
    return round(float(np.percentile(np.abs(xs), 99)), 2) if len(xs) else None


def bench_placement(plant, n: int = 340, seed: int = 0) -> dict:
    """The placed mouth's error along the approach, each estimator alone and fused
    (:func:`placement_samples`, four frames a sample), against ``feeding.placement_error_mm``:
    ``verdict`` is FAIL when the fused p99 on the deep side (``p99_deep``: the mouth placed
    beyond the truth, what the stand-off's sum pays for) plus the calibration's residual
    exceeds it; ``p99_abs`` is either way."""
    from robobk.config.urdf import spoon_bowl_reach
    from robobk.feeding.actions import load_feeding_params
    from robobk.safety import load_safety_limits

    from collections import Counter

    rows = placement_samples(plant, n, seed)
    placed = [r for r in rows if not r["refused"]]
    out = {"samples": len(rows), "frames": 4 * len(rows), "placed": len(placed),
           "refused": len(rows) - len(placed),
           "refusals": dict(Counter(r["refused"].split(":")[0] for r in rows if r["refused"]))}
    for k in ("mono", "tri", "fused"):
        xs = [r[k] for r in (placed if k == "fused" else rows) if r.get(k) is not None]
        spread = _spread(xs) if xs else {}
        spread["samples"] = spread.pop("frames", 0)
        out[k] = {"p99_abs": _p99(xs), "p99_deep": _p99([max(x, 0.0) for x in xs]) if xs else None,
                  **spread}
    # the fused error by the scene's variations (the light; the head turned more than 8 deg)
    def group(r):
        return (r["light"] or "even light").split()[0]
    by = {}
    for name, pick in (("even light", lambda r: group(r) == "even"), ("dim", lambda r: group(r) == "dim"),
                       ("backlit", lambda r: group(r) == "backlit"),
                       ("head turned > 8 deg", lambda r: abs(r["yaw_deg"]) > 8.0)):
        sub = [r for r in rows if pick(r)]
        xs = [r["fused"] for r in sub if not r["refused"] and r.get("fused") is not None]
        by[name] = {"samples": len(sub), "placed": len(xs), "fused_p99_abs": _p99(xs),
                    "fused_p99_deep": _p99([max(x, 0.0) for x in xs]),
                    "image_too_poor": sum("image is too poor" in r["refused"] for r in sub)}
    out["by_condition"] = by
    residual = CALIBRATION_RESIDUAL_MM
    term = load_feeding_params().placement_error_mm
    f = plant.scenario.feeding
    margin = (f.stand_off_mm - 1000 * load_safety_limits().keepout_m
              - 1000 * spoon_bowl_reach(plant.scenario) - f.head_motion_mm)
    # the term pays for the deep side (the mouth placed beyond the truth: the spoon goes on
    # towards the person); a short placement stops the spoon early (a bite the person must
    # lean further for), counted apart: beyond the person's lean (bite_reach_m − stand-off)
    p99 = out["fused"]["p99_deep"]
    lean_mm = 1000 * plant.person.script.bite_reach_m - f.stand_off_mm
    out["fused"]["short_beyond_lean"] = sum(1 for r in placed if r["fused"] < -lean_mm)
    out.update({"calibration_residual_mm": residual, "placement_error_mm": term,
                "margin_before_term_mm": round(margin, 1),
                "margin_left_at_worst_mm": None if p99 is None else
                round(margin - out["fused"].get("max", 0.0), 1),
                "verdict": "FAIL" if p99 is None or p99 + residual > term else "PASS"})
    return out


#: the simulated camera's calibration is exact (models/camera.yaml is the render's); a
#: calibrated real camera adds the spread ``robobk calibrate handeye`` reports
CALIBRATION_RESIDUAL_MM = 0.0


def bench_meal(bites=3) -> dict:
    from robobk.sim.runner import run_meal

    r = run_meal(bites=bites, camera=True)
    s = r.summary
    return {"bites": bites, "sim_s": s["sim_time_s"], "wall_s": s["wall_time_s"],
            "x_real_time": s["real_time_factor"], "bites_delivered": s["bites_delivered"],
            "violations": len(s["violations"]), "vision": s["vision"]}


def bench_vision(quick: bool = False) -> dict:
    plant, frames, render = _rendered_frames(8 if quick else 40)
    render = render_figures(render, plant.renderer)
    # the other engine, for comparison, in a process of its own (one engine kind a process)
    render_vtk = render if plant.renderer == "vtk" else _render_elsewhere("vtk", 8 if quick else 40)
    speed = bench_speed(frames, 0.5 if quick else 3.0)
    photos = bench_photos()
    ibvs = bench_ibvs(plant, 3, 2, [(0.0, 0.0, 0.0)]) if quick else bench_ibvs(plant)
    acc = bench_accuracy(plant, (0.2, 0.6) if quick else (0.2, 0.3, 0.4, 0.5, 0.6))
    bias = bench_depth_bias(plant)
    placement = bench_placement(plant, 40 if quick else 340)
    meal = bench_meal(1 if quick else 3)
    return {
        "face_mouth_fps_tracking": speed["tracking"],
        "face_mouth_fps_detecting": speed["detecting"],
        "precision": photos["precision"], "recall": photos["recall"],
        "photos": {k: photos[k] for k in ("positives", "negatives", "true_positives",
                                          "false_positives")},
        "astronaut_mouth_error_face_widths": photos["astronaut_mouth_error_face_widths"],
        "ibvs_worst_time_to_centre_s": ibvs["worst_s"],
        "ibvs_fraction_within_5s": ibvs["fraction_within_s"],
        "ibvs": {k: ibvs[k] for k in ("starts", "grid", "median_s", "never_centred", "slowest")},
        "mouth_error_px_median": acc["mouth_error_px_median"],
        "distance_error_rel_median": acc["distance_error_rel_median"],
        "mouth_depth_bias_mm": bias,
        "placement_mm": placement,
        "render_ms_median": render["median"],
        "render_ms": render,
        "render_ms_vtk": render_vtk,
        "meal_3_bites_camera_x_real_time": meal["x_real_time"],
        "meal": {k: meal[k] for k in ("bites", "sim_s", "wall_s", "bites_delivered", "violations")},
    }


def to_markdown(r: dict) -> str:
    rows = ["| figure | measured | target |", "|---|---|---|"]
    for k, v in r.items():
        t = TARGETS.get(k)
        if isinstance(v, dict):
            v = ", ".join(f"{a}: {b}" for a, b in v.items())
        rows.append(f"| {k} | {v} | {'' if t is None else ('≤ ' if k.endswith(('_s', 'median', 'widths')) else '≥ ') + str(t)} |")
    return "\n".join(rows) + ("\n\nPhotographs: scikit-image's `lfw_subset` (100 faces from Labeled "
                              "Faces in the Wild and 100 non-faces), `astronaut`, `camera` and five "
                              "pictures without a face; simulated frames: the Drake camera at the "
                              "detect pose.")


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(bench_vision(quick="--quick" in sys.argv), indent=2))
