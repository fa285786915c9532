"""The ``robobk`` command line.

Every module in :mod:`robobk.commands` contributes one sub-command through its
``register(subparsers)`` function; the sub-parser's ``func(args)`` returns the
exit code.  Errors in the user's input (a malformed net, scenario or command)
end with exit status 2 and a message on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from petri.errors import PetriError

from . import __version__, commands
from .errors import RobobkError

EXIT_BAD_INPUT = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robobk",
        description="RoboBK: check, verify, simulate and run the feeding robot's Petri net.",
    )
    parser.add_argument("--version", action="version", version=f"robobk {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        module.register(sub)
    return parser




def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    try:
        return int(args.func(args) or 0)
    except (PetriError, RobobkError, OSError) as exc:
        print(f"robobk {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"robobk {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
