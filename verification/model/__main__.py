"""``python -m verification.model [OUT_DIR] [--json]``: the model checks without the CLI."""

import argparse
import sys

from . import run_model_verification


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m verification.model",
                                description="Check the arm model with Drake; write model-report.*")
    p.add_argument("out_dir", nargs="?", default="out/model")
    p.add_argument("--json", action="store_true", help="print the checks as JSON")
    args = p.parse_args(argv)
    from robobk.errors import RobobkError
    from petri.errors import PetriError

    try:
        return run_model_verification(args.out_dir, as_json=args.json)
    except (RobobkError, PetriError, OSError) as exc:
        print(f"verify model: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
