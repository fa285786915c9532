"""``robobk verify-model``: the arm model checked with Drake (:mod:`verification.model`).

URDF validity, DH vs Drake kinematics, load and torque margins, collisions along every
named-pose trajectory, the workspace; writes ``model-report.html`` and ``.json``.
Exit status: 0 every check passes, 1 one fails, 2 bad input.
"""

from __future__ import annotations

import sys


def register(sub) -> None:
    p = sub.add_parser("verify-model", help="check the arm model with Drake (URDF, kinematics, "
                                            "loads, collisions, workspace)",
                       description=__doc__.split("\n\n")[1])
    p.add_argument("--out", metavar="DIR", default="verification-report",
                   help="report directory (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="also print model-report.json on stdout")
    p.add_argument("--printed", metavar="DIR", nargs="?", const="models/printed",
                   help="check the printed arm's model (robobk parts; default DIR "
                        "%(const)s) and say which figures changed against the hand estimates")
    p.set_defaults(func=run)


def run(args) -> int:
    try:
        from verification.model import run_model_verification
    except ImportError as exc:
        print(f"robobk verify-model: error: the arm-model checks are not available ({exc})",
              file=sys.stderr)
        return 2
    printed = None
    if args.printed is not None:
        from pathlib import Path

        from robobk.errors import DataFileError
        from robobk.parts.model import PRINTED_DIR

        printed = PRINTED_DIR if args.printed == "models/printed" else Path(args.printed)
        if not (printed / "model.json").is_file() or not (printed / "robobk.urdf").is_file():
            raise DataFileError(str(printed), None, "a printed arm's model (robobk.urdf and "
                                "model.json, written by robobk parts)", "no such model")
    return int(run_model_verification(args.out, as_json=args.json, printed=printed) or 0)
