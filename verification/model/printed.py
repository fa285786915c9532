"""The printed arm (``robobk parts``) against the hand-estimated URDF.

``robobk verify-model --printed [DIR]`` runs every model check on the printed arm's model
(``models/printed/`` by default: the URDF whose masses and inertias are the CAD volumes' plus
the catalogue parts', with the meshes as visual and convex pieces as collision geometry), so
the torque, load, holding and collision checks (the assembly check: no two parts of the arm
touch at any named pose or along any swept trajectory, except across a joint, which Drake
filters) run on what a maker prints.  ``urdf.matches_seed`` does not apply (the masses are
not the seed's by design); in its place:

* ``printed.up_to_date`` — the model's stamp equals the sha256 of ``arm.yaml``,
  ``parts.yaml`` and the parts code (a changed length must be regenerated);
* ``printed.inertia_from_cad`` — the URDF as Drake parses it carries the masses, centres of
  mass and inertias computed from the parts (``model.json``);
* ``printed.vs_hand`` — which figures changed against the hand estimates and why: each
  link's mass and what it is made of, each joint's peak torque, the largest payload, the
  drives-off gravity torques.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .check import Check

__all__ = ["check_printed", "check_up_to_date", "urdf_inertials"]

DISTAL = {"J1": ["Link_1", "Link_2", "Link_3", "Link_4", "Camera_Link"],
          "J2": ["Link_2", "Link_3", "Link_4", "Camera_Link"],
          "J3": ["Link_3", "Link_4", "Camera_Link"], "J4": ["Link_4"]}


def urdf_inertials(urdf) -> dict:
    """``{link: (mass, com (3,), inertia about the COM (3×3))}`` as Drake parses ``urdf``."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    model = Parser(plant).AddModels(str(urdf))[0]
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    out = {}
    for bi in plant.GetBodyIndices(model):
        body = plant.get_body(bi)
        M = body.CalcSpatialInertiaInBodyFrame(ctx)
        com = np.asarray(M.get_com())
        I_o = M.CalcRotationalInertia().CopyToFullMatrix3()
        m = M.get_mass()
        I_c = I_o - m * (np.dot(com, com) * np.eye(3) - np.outer(com, com))
        out[body.name()] = (m, com, I_c)
    return out


def _load_figures(sc, arm):
    from robobk.config.poses import pose_sequence

    from .checks_holding import check_drives_off_holding
    from .checks_loads import check_drake_loads
    from .trajectories import feeding_approach, named_pose_tour

    names, poses = pose_sequence(scenario=sc)
    tour = named_pose_tour(names, poses, arm, sc)
    approach = feeding_approach(poses, arm, sc)
    loads, _ = check_drake_loads(sc, arm, poses, tour, approach)
    hold, _ = check_drives_off_holding(sc, arm, tour, approach)
    by = {c.id: c for c in loads + hold}
    return {"peak_torque_Nm": by["load.drake_margins"].details["max_torque_Nm"],
            "largest_payload_N": by["load.largest_payload"].value,
            "drives_off_gravity_Nm": by["load.drives_off_holding"].details["gravity_motor_Nm"],
            "horizontal_torque_Nm": by["load.urdf_static_horizontal"].details["torques_Nm"]}


def check_up_to_date(mdir, arm) -> Check:
    """``printed.up_to_date``: the model's stamp is the current files' (module docstring)."""
    from robobk.parts.spec import PARTS_FILE, model_hash

    doc = json.loads((Path(mdir) / "model.json").read_text())
    stamp = model_hash(arm.file, PARTS_FILE)
    return Check("printed.up_to_date",
                 f"the printed model in {mdir} was generated from the current arm.yaml, "
                 f"parts.yaml and parts code (stamp {doc['stamp'][:12]}…, files "
                 f"{stamp[:12]}…)" + ("" if doc["stamp"] == stamp else
                                      f"; regenerate it: robobk parts --out {mdir} --model-only"),
                 doc["stamp"] == stamp, doc["stamp"][:12], stamp[:12])


def check_printed(model_dir=None, arm=None, printed_figures=None) -> list[Check]:
    """The three ``printed.*`` checks (module docstring)."""
    from robobk.config.scenario import default_scenario
    from robobk.kinematics import default_arm
    from robobk.parts.model import PRINTED_DIR, printed_scenario

    arm = arm or default_arm()
    mdir = Path(model_dir or PRINTED_DIR)
    doc = json.loads((mdir / "model.json").read_text())
    out = [check_up_to_date(mdir, arm)]
    sc_p = printed_scenario(mdir)
    got = urdf_inertials(sc_p.path("urdf"))
    worst = 0.0
    for link, v in doc["links"].items():
        m, com, I = got[link]
        scale = max(np.abs(v["inertia_kg_m2"]).max(), 1e-12)
        worst = max(worst, abs(m - v["mass_kg"]) / max(v["mass_kg"], 1e-9),
                    float(np.abs(com - v["com_m"]).max()) / 1e-3,
                    float(np.abs(I - np.array(v["inertia_kg_m2"])).max()) / scale)
    out.append(Check("printed.inertia_from_cad",
                     f"the printed URDF's masses, centres of mass and inertias, as Drake parses "
                     f"them, are the parts' computed ones (model.json; worst relative "
                     f"difference {worst:.1e})", worst < 1e-6, worst, 1e-6))
    hand = urdf_inertials(default_scenario().path("urdf"))
    fig_h = _load_figures(default_scenario(), arm)
    fig_p = printed_figures or _load_figures(sc_p, arm)
    lines, table = [], []
    for link, v in doc["links"].items():
        mh, mp = hand[link][0], v["mass_kg"]
        parts = sorted(v["bodies"], key=lambda b: -b[1])[:3]
        why = ", ".join(f"{n} {m * 1000:.0f} g" for n, m in parts)
        table.append({"link": link, "hand_kg": mh, "printed_kg": mp,
                      "com_shift_mm": float(np.linalg.norm(np.array(v["com_m"]) - hand[link][1])
                                            * 1000), "made_of": v["bodies"]})
        if abs(mp - mh) > 0.005:
            lines.append(f"{link} {mh * 1000:.0f} → {mp * 1000:.0f} g ({why})")
    for i, j in enumerate(arm.names):
        a, b = fig_h["peak_torque_Nm"][i], fig_p["peak_torque_Nm"][i]
        dm = sum(doc["links"][k]["mass_kg"] - hand[k][0] for k in DISTAL[j])
        lines.append(f"{j} peak torque {a:.3f} → {b:.3f} N·m (the links it carries "
                     f"{'gained' if dm > 0 else 'lost'} {abs(dm) * 1000:.0f} g)")
    lines.append(f"largest payload {fig_h['largest_payload_N']:.3f} → "
                 f"{fig_p['largest_payload_N']:.3f} N (J4 binds; Link_4 now carries the holder, "
                 f"the load cell and the spoon: {doc['links']['Link_4']['mass_kg'] * 1000:.0f} g "
                 f"against the seed's {hand['Link_4'][0] * 1000:.1f} g)")
    lines.append("drives-off gravity at the motor shafts " + ", ".join(
        f"{j} {a:.4f} → {b:.4f}" for j, a, b in zip(arm.names, fig_h["drives_off_gravity_Nm"],
                                                      fig_p["drives_off_gravity_Nm"])) + " N·m")
    out.append(Check("printed.vs_hand",
                     "changed against the hand-estimated URDF (models/robobk.urdf): "
                     + "; ".join(lines), True, len(lines), None,
                     {"links": table, "hand": fig_h, "printed": fig_p}))
    return out
