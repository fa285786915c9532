"""The arm you can print: parametric parts from ``models/arm.yaml`` and ``models/parts.yaml``.

* :mod:`robobk.parts.spec` — the parts file's schema and ranges;
* :mod:`robobk.parts.geometry` — the parts as CadQuery solids, in their links' URDF frames;
* :mod:`robobk.parts.build` — meshes, print orientation, material, mass and print time, STL/STEP;
* :mod:`robobk.parts.model` — the printed arm's URDF (CAD inertias, mesh visuals, convex
  collision pieces) and its scene, for Drake;
* :mod:`robobk.parts.render` — the picture of the assembled arm.

``robobk parts --out DIR`` (:mod:`robobk.commands.parts`) runs :func:`generate`.  The printed
model committed in ``models/printed/`` is :func:`generate`'s ``model`` output for the shipped
files; its ``model.json`` carries the stamp (:func:`robobk.parts.spec.model_hash`) a test
compares with the files, so the committed model cannot fall behind ``arm.yaml``.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["generate", "bill_of_parts"]


def bill_of_parts(parts_list, parts) -> dict:
    """Totals of the printed parts: material, PLA mass, print time, the bed check."""
    from .build import fits_bed

    bed = parts.print.bed_mm
    rows = [dict(p.summary(), fits_bed=fits_bed(p.print_size_mm, bed)) for p in parts_list]
    return {"bed_mm": list(bed), "parts": rows,
            "total": {"parts": len(rows),
                      "extruded_cm3": round(sum(p.extruded_mm3 for p in parts_list) / 1000, 1),
                      "mass_g": round(sum(p.mass_g for p in parts_list), 1),
                      "print_h": round(sum(p.print_s for p in parts_list) / 3600, 1)}}


def generate(out_dir, arm=None, parts=None, cad: bool = True, picture: bool = True,
             model_dir=None, urdf_uri=None) -> dict:
    """Build every part and write them; returns the bill of parts (with ``model``).

    ``out_dir`` gets ``stl/``, ``step/`` (when ``cad``), ``bill.json``, ``bill.md``,
    ``assembly.png`` (when ``picture``) and ``model/`` (or ``model_dir``): the printed arm's
    URDF, meshes, scene and ``model.json``.
    """
    import json

    from ..kinematics import default_arm
    from .build import build_parts, write_cad
    from .geometry import Layout
    from .model import write_model
    from .spec import PARTS_FILE, load_parts, model_hash

    arm = arm or default_arm()
    parts = parts or load_parts()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    layout = Layout(arm, parts)
    plist = build_parts(arm, parts, layout)
    bill = bill_of_parts(plist, parts)
    stamp = model_hash(arm.file or "", parts.file or PARTS_FILE)
    mdir = Path(model_dir) if model_dir is not None else out / "model"
    model = write_model(arm, parts, plist, layout, mdir, stamp, urdf_uri)
    bill["model"] = {"stamp": stamp,
                     "links": {k: {"mass_kg": round(v["mass_kg"], 4)}
                               for k, v in model["links"].items()}}
    if cad:
        bill["files"] = write_cad(plist, out)
    if picture:
        from .render import render_assembly
        bill["picture"] = str(render_assembly(arm, parts, layout, plist, out / "assembly.png",
                                              mdir / "robobk.urdf"))
    (out / "bill.json").write_text(json.dumps(bill, indent=1) + "\n")
    (out / "bill.md").write_text(bill_markdown(bill))
    return bill


def bill_markdown(bill) -> str:
    lines = ["| part | link | print up | PLA (cm³) | mass (g) | print (min) | size on the bed (mm) |",
             "|---|---|---|---|---|---|---|"]
    for r in bill["parts"]:
        lines.append(f"| {r['name']} | {r['link']} | {r['print_up']} | {r['extruded_cm3']} | "
                     f"{r['mass_g']} | {r['print_min']} | "
                     f"{' × '.join(f'{x:.0f}' for x in r['print_size_mm'])} |")
    t = bill["total"]
    lines.append(f"| **{t['parts']} parts** | | | **{t['extruded_cm3']}** | **{t['mass_g']}** | "
                 f"**{t['print_h']} h** | |")
    return "\n".join(lines) + "\n"
