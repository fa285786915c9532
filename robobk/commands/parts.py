"""``robobk parts --out DIR``: the arm's printed parts, generated from the arm's data files.

Builds every printed part with CadQuery from ``models/arm.yaml`` (the DH table's link lengths)
and ``models/parts.yaml`` (print tolerance, fits, walls, belts, catalogue parts), and writes
``DIR/stl/*.stl`` (each part in its print orientation), ``DIR/step/*.step``, the bill of
printed parts (``bill.md``, ``bill.json``: material, PLA mass, print time), a picture of the
assembled arm (``assembly.png``) and ``DIR/model/``: the printed arm for Drake (URDF with the
parts' masses and inertias, meshes, scene). Every part is checked closed and on the bed.
Exit status: 0 written and every part closed and on the bed, 1 a part is not, 2 bad input.
"""

from __future__ import annotations

import json
import sys


def register(sub):
    p = sub.add_parser("parts", help="write the printed parts (STL, STEP), their bill and the "
                                     "printed arm's URDF, generated from models/arm.yaml",
                       description=__doc__.split("\n\n")[1])
    p.add_argument("--out", metavar="DIR", required=True, help="output directory")
    p.add_argument("--arm", metavar="FILE", help="arm file (default: models/arm.yaml)")
    p.add_argument("--parts", metavar="FILE", help="parts file (default: models/parts.yaml)")
    p.add_argument("--model-only", action="store_true",
                   help="write only the printed arm's model into DIR (as models/printed/ is "
                        "made), no STL, STEP or picture")
    p.add_argument("--json", action="store_true", help="print the bill as one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..kinematics import load_arm
    from ..parts.geometry import Layout
    from ..parts.spec import load_parts

    arm = load_arm(args.arm)                 # the data first: a bad file costs no CAD import
    parts = load_parts(args.parts)
    Layout(arm, parts)
    try:
        import cadquery  # noqa: F401
        import trimesh  # noqa: F401
    except ImportError as exc:
        print(f"robobk parts: error: the CAD library is not installed ({exc}); "
              "install it with make setup (cadquery, trimesh)", file=sys.stderr)
        return 2
    from ..parts import generate
    if args.model_only:
        bill = generate(args.out, arm, parts, cad=False, picture=False, model_dir=args.out,
                        urdf_uri=_package_uri(args.out))
    else:
        bill = generate(args.out, arm, parts)
    bad = [r["name"] for r in bill["parts"]
           if not (r["watertight"] and r["is_volume"] and r["fits_bed"])]
    if args.json:
        print(json.dumps(bill, ensure_ascii=False))
    else:
        t = bill["total"]
        print(f"{t['parts']} printed parts: {t['extruded_cm3']} cm³ of PLA, {t['mass_g']} g, "
              f"about {t['print_h']} h of printing (bill: {args.out}/bill.md)")
        for name, v in bill["model"]["links"].items():
            print(f"  {name:12s} {v['mass_kg'] * 1000:8.1f} g (printed + catalogue parts)")
    for name in bad:
        print(f"robobk parts: {name} is not a closed manifold on the "
              f"{' x '.join(f'{x:g}' for x in bill['bed_mm'])} mm bed", file=sys.stderr)
    return 1 if bad else 0


def _package_uri(out):
    """``package://robobk/...`` when ``out`` is under models/ (the committed model)."""
    from pathlib import Path

    from ..kinematics.arm import MODELS_DIR

    try:
        rel = Path(out).resolve().relative_to(MODELS_DIR.resolve())
    except ValueError:
        return None
    return f"package://robobk/{rel.as_posix()}/robobk.urdf"
