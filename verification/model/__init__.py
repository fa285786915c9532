"""Model verification: the arm's URDF, kinematics, loads and collisions, checked with Drake.

:func:`run_model_verification` runs every check and writes
``model-report.html`` and ``model-report.json``; ``robobk verify-model``
calls it.  Exit status 0 when every check passed, 1 otherwise.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

__all__ = ["run_model_verification", "model_checks"]

NOTES = [
    "World frame = the DH base frame: x towards the person, z up, origin on the joint-1 axis "
    "at the base's underside.  URDF joint angles are q_urdf = sign·q_dh + offset "
    "(models/arm.yaml): J1 −θ₁, J2 θ₂ − 90°, J3 θ₃, J4 θ₄; base_link yawed +90°.",
    "(!) The seed's closed-form ⁰T₄ is not the product of its DH matrices; the closed form "
    "here is derived from the product and checked against it.",
    "(!) The seed's joint-4 payload bound 0.699 N does not follow from T₄ = 0.04 N·m; the "
    "corrected bound is 0.717 N.  (!) The seed's I₃ formula prints m₃ = 0.012 kg; 0.125 kg "
    "is meant and gives the printed 0.0006 kg·m².",
    "The DH model and the URDF differ by the URDF tool's constant 1.68 mm offset across link 4 "
    "(Joint_tool y = −1.6819 mm) and 0.02 mm along it; the DH lateral offset d₂+d₃+d₄ = 0.3 mm "
    "is the URDF's −34 −40 +67.7 +6 mm and agrees exactly.",
    "The spoon bowl (40 × 25 mm) cannot fold past the camera: J4 must stay above about −72° "
    "relative to the forearm, so the detect pose looks 30° down with the spoon level.",
    "J4 limits the payload: 0.04 N·m on a 63 mm lever leaves about 0.63 N (64 g) at the spoon.",
]


def model_checks(scenario=None, arm=None, rng=0):
    """Run every check; ``(checks, plot_data)``."""
    from robobk.kinematics import default_arm, inverse_many, workspace
    from robobk.config.poses import pose_sequence
    from robobk.config.scenario import bowl_position, default_scenario, mouth_position

    from .check import Check
    from .checks_collision import check_collisions
    from .checks_kinematics import (check_kinematics, drake_tool_positions,
                                    seed_fk_trajectory, seed_ik_path)
    from .checks_holding import check_drives_off_holding
    from .checks_loads import check_drake_loads, check_seed_loads
    from .checks_urdf import check_urdf
    from .scene import ModelScene
    from .trajectories import feeding_approach, named_pose_tour

    sc = scenario or default_scenario()
    arm = arm or default_arm()
    checks = []
    checks += check_urdf(sc, arm)
    names, poses = pose_sequence(scenario=sc)
    lim_ok = all(bool(arm.within_limits(q)) for q in poses.values())
    checks.append(Check("poses.reachable",
                        f"{len(poses)} named poses ({', '.join(poses)}) are reachable and "
                        "within the joint limits", lim_ok, len(poses), None))
    checks += check_kinematics(sc, arm, poses, rng)
    tour = named_pose_tour(names, poses, arm, sc)
    approach = feeding_approach(poses, arm, sc)
    checks += check_seed_loads()
    load_checks, load_profile = check_drake_loads(sc, arm, poses, tour, approach)
    checks += load_checks
    checks += check_drives_off_holding(sc, arm, tour, approach)[0]
    scene = ModelScene(sc, arm)
    col_checks, clearance = check_collisions(sc, arm, poses, tour, approach, scene)
    checks += col_checks

    t_fk, q_fk = seed_fk_trajectory()
    from robobk.kinematics import spoon_position

    p_dr, _ = drake_tool_positions(q_fk, arm, sc)
    t_ik, p_ik = seed_ik_path()
    qu, oku = inverse_many(p_ik, 0.0, "up", arm)
    qd, okd = inverse_many(p_ik, 0.0, "down", arm)
    _, cloud = workspace(2000, rng=1, arm=arm)
    plot_data = {
        "cloud": cloud, "bowl": bowl_position(sc), "mouth": mouth_position(sc),
        "fk_t": t_fk, "fk_q": q_fk, "fk_p_dh": spoon_position(q_fk, arm), "fk_p_drake": p_dr,
        "ik_t": t_ik, "ik_p": p_ik, "ik_ok": oku | okd,
        "ik_q": np.where(oku[:, None], qu, qd),
        "loads": load_profile, "clearance": clearance,
        "clearance_limit_mm": sc.checks.collision_clearance_mm,
    }
    return checks, plot_data


def printed_checks(model_dir=None):
    """Every model check on the printed arm (:mod:`verification.model.printed`)."""
    from robobk.parts.model import printed_scenario

    from .printed import check_printed

    checks, data = model_checks(printed_scenario(model_dir))
    by = {c.id: c for c in checks}
    figures = {"peak_torque_Nm": by["load.drake_margins"].details["max_torque_Nm"],
               "largest_payload_N": by["load.largest_payload"].value,
               "drives_off_gravity_Nm": by["load.drives_off_holding"].details["gravity_motor_Nm"],
               "horizontal_torque_Nm": by["load.urdf_static_horizontal"].details["torques_Nm"]}
    checks = [c for c in checks if c.id != "urdf.matches_seed"]
    return checks + check_printed(model_dir, printed_figures=figures), data


def run_model_verification(out_dir, as_json: bool = False, scenario=None, plots: bool = True,
                           stream=None, printed=None) -> int:
    """Run the model checks and write ``model-report.html`` / ``.json`` to ``out_dir``.

    Parameters
    ----------
    out_dir : path
    as_json : bool
        Print ``{"checks": [{"id", "text", "passed", "value", "limit"}, ...]}`` on stdout
        instead of the text summary.
    scenario : Scenario, optional
        Defaults to ``models/scenario.yaml``.
    plots : bool
        Draw the matplotlib figures into the HTML report.
    printed : path, optional
        Check the printed arm's model in this directory (``robobk parts``) instead, and
        compare it with the hand-estimated URDF.

    Returns
    -------
    int
        0 when every check passed, 1 otherwise.
    """
    import pydrake

    from .report import make_plots, write_report

    stream = stream or sys.stdout
    t0 = time.perf_counter()
    checks, data = printed_checks(printed) if printed else model_checks(scenario)
    figs = make_plots(data) if plots else {}
    seconds = time.perf_counter() - t0
    meta = {"seconds": seconds, "drake": getattr(pydrake, "__version__", "1.x"), "notes": NOTES}
    hpath, jpath = write_report(out_dir, checks, figs, meta)
    failed = [c for c in checks if not c.passed]
    if as_json:
        print(json.dumps({"checks": [c.summary() for c in checks]}, ensure_ascii=False),
              file=stream)
    else:
        for c in checks:
            print(f"{'PASS' if c.passed else 'FAIL'}  {c.id:32s} {c.text}", file=stream)
        print(f"{len(checks) - len(failed)}/{len(checks)} model checks passed in "
              f"{seconds:.1f} s; report: {hpath}", file=stream)
    return 1 if failed else 0
