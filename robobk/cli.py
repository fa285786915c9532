"""The ``robobk`` command line.

Every module in :mod:`robobk.commands` contributes one sub-command through its
``register(subparsers)`` function; the sub-parser's ``func(args)`` returns the
exit code.  A command line that starts with a command's name imports only that
command's module (``robobk check`` does not pay for the simulator's or the
panel's imports); ``robobk --help`` imports them all, and each keeps its heavy
imports (numpy, numba, Drake, OpenCV) inside the functions that need them.  Errors in the user's input (a malformed net, scenario or command)
end with exit status 2 and a message on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from petri.errors import PetriError

from . import __version__, commands
from .errors import RobobkError

EXIT_BAD_INPUT = 2


def command_modules() -> list[str]:
    """The modules of :mod:`robobk.commands`, one per sub-command, sorted."""
    return sorted(f[:-3] for d in commands.__path__ for f in os.listdir(d)
                  if f.endswith(".py") and not f.startswith("_"))


class _Parser(argparse.ArgumentParser):
    """argparse's parser, sub-commands included (``add_subparsers`` makes them of this class),
    that strips the reST markup when help is shown rather than when it is built, and sizes its
    help to the terminal without :mod:`shutil` (which argparse imports for every argument it
    adds, and which imports the compression modules): a check needs neither."""

    def _get_formatter(self):
        return self.formatter_class(prog=self.prog, width=_columns() - 2)

    def format_help(self):
        _plain_help(self)
        return super().format_help()


def _columns() -> int:
    """The terminal's width as :func:`shutil.get_terminal_size` finds it ($COLUMNS, the
    terminal, or 80)."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


def build_parser(argv=None) -> argparse.ArgumentParser:
    """The parser; with ``argv`` starting with a command's name, only that command."""
    parser = _Parser(
        prog="robobk",
        description="RoboBK: check, verify, simulate and run the feeding robot's Petri net.",
    )
    parser.add_argument("--version", action="version", version=f"robobk {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    names = command_modules()
    first = argv[0].replace("-", "_") if argv else None
    for name in [first] if first in names else names:
        importlib.import_module(f"{commands.__name__}.{name}").register(sub)
    return parser


def plain(text):
    """Help text without reST markup (the descriptions are the commands' docstrings):
    ``:class:`~a.b.C``` → ``C``, ``:mod:`a.b``` → ``a.b``, double back-quotes → none.

    >>> plain(":class:`~robobk.plants.serial.SerialPlant` on ``--port sim``")
    'SerialPlant on --port sim'
    """
    import re

    if not text:
        return text
    text = re.sub(r":[a-z]+:`~[\w.]*?\.?(\w+)`", r"\1", text)
    text = re.sub(r":[a-z]+:`([^`]+)`", r"\1", text)
    return text.replace("``", "")


def _plain_help(parser) -> None:
    """Strip reST markup from every description and option help, sub-commands included."""
    parser.description = plain(parser.description)
    for action in parser._actions:
        if isinstance(action.help, str):
            action.help = plain(action.help)
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                choice.help = plain(choice.help)
            for child in action.choices.values():
                _plain_help(child)


def main(argv=None) -> int:
    """Run one command; the single error boundary of every command.

    A failure on user data (a malformed file, an unknown name, a value out of
    range, a file that cannot be read) ends with exit status 2 and one message;
    a failure that is a bug ends with exit status 2 and a one-line "internal
    error" (the traceback only with ``ROBOBK_DEBUG=1``).  Never a traceback
    with exit 1, which would read as "a property fails".
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:            # argparse: a bad flag (2), or --help/--version (0)
        return exc.code if isinstance(exc.code, int) else EXIT_BAD_INPUT
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    name = f"robobk {args.command}"
    try:
        return int(args.func(args) or 0)
    except (PetriError, RobobkError, OSError) as exc:
        print(f"{name}: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (RecursionError, MemoryError) as exc:
        print(f"{name}: error: the input is too large or too deeply nested to process "
              f"({type(exc).__name__}); see docs/limits.md", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{name}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # the boundary: a bug still ends with one line, not a stack
        if os.environ.get("ROBOBK_DEBUG"):
            raise
        print(f"{name}: internal error: {type(exc).__name__}: {_one_line(exc)} "
              "(please report it with the command line; ROBOBK_DEBUG=1 prints the traceback)",
              file=sys.stderr)
        return EXIT_BAD_INPUT


def _one_line(exc, limit: int = 2000) -> str:
    text = " ".join(str(exc).split("\n")).strip() or type(exc).__name__
    return text if len(text) <= limit else text[:limit] + "…"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
