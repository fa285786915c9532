"""Input limits: every reader of user data stops at these bounds, before expanding anything.

A hostile or mistaken file must not exhaust memory or time, nor crash a reader
with a Python error instead of a message naming what was wrong.  Every limit
is a named constant here and documented in ``docs/limits.md``; the readers
raise :class:`~petri.errors.NetFileError` (or a subclass) when one is reached.

Examples
--------
>>> parse_int("42", "x.yaml", "line 3", "a token count")
42
>>> parse_int("٣", None, None, "a token count")
Traceback (most recent call last):
...
petri.errors.NetFileError: <data>: expected a token count as decimal ASCII digits, found '٣'
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

from .errors import NetFileError

__all__ = [
    "MAX_FILE_BYTES", "MAX_YAML_ALIASES", "MAX_YAML_NODES", "MAX_NESTING", "MAX_INT", "MIN_INT",
    "MAX_INT_DIGITS", "MAX_TOKENS", "MAX_NAME_CHARS", "MAX_PLACES", "MAX_TRANSITIONS", "MAX_DENSE_CELLS",
    "MAX_FORMULA_CHARS", "MAX_FORMULA_DEPTH", "MAX_LOG_LINE_BYTES", "EXCERPT_CHARS",
    "read_bounded", "parse_int", "check_int", "check_name", "excerpt",
]

#: Largest file any reader accepts (nets, properties, scenarios, logs).
MAX_FILE_BYTES = 64 * 1024 * 1024
#: Alias references (``*name``) per YAML document; data files need none or a few.
MAX_YAML_ALIASES = 100
#: Values built from one YAML document, counting every alias expansion.
MAX_YAML_NODES = 1_000_000
#: Nesting depth of YAML collections, XML elements (PNML pages, MCC formulas), JSON.
MAX_NESTING = 100
#: Integers are 64-bit signed everywhere (token counts, weights, seeds, limits).
MAX_INT = 2**63 - 1
MIN_INT = -(2**63)
#: Digits of an integer literal before it is refused unread (int64 has 19).
MAX_INT_DIGITS = 20
#: Tokens in a place, arc weights and capacities: far below 2^63, so that sums of
#: markings and the engine's counters cannot overflow.
MAX_TOKENS = 2**31 - 1
#: Characters of a place, transition, signal or net name.
MAX_NAME_CHARS = 200
#: Net size: places, transitions, and cells of the dense |P|×|T| matrices.
MAX_PLACES = 100_000
MAX_TRANSITIONS = 100_000
MAX_DENSE_CELLS = 10_000_000
#: A CTL formula's length in characters and its operator nesting.
MAX_FORMULA_CHARS = 100_000
MAX_FORMULA_DEPTH = MAX_NESTING
#: One JSONL log record.
MAX_LOG_LINE_BYTES = 1024 * 1024
#: Characters of user data quoted in an error message.
EXCERPT_CHARS = 40

_ASCII_INT = re.compile(r"[+-]?[0-9]+")
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\ud800-\udfff]")


def read_bounded(path, what: str = "a file", limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    Devices (``/dev/zero``), FIFOs, sockets and directories are refused before
    they are opened for reading, so a reader can neither hang nor grow without
    bound.
    """
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise NetFileError(str(p), None, f"an existing {_noun(what)}", "no such file") from None
    except OSError as exc:
        raise NetFileError(str(p), None, f"a readable {_noun(what)}", exc.strerror or "an OS error") from None
    if stat.S_ISDIR(st.st_mode):
        raise NetFileError(str(p), None, what, "a directory")
    if not stat.S_ISREG(st.st_mode):
        raise NetFileError(str(p), None, f"{what} (a regular file)", _kind(st.st_mode))
    if st.st_size > limit:
        raise NetFileError(str(p), None, f"{what} of at most {limit} bytes", f"{st.st_size} bytes")
    try:
        with open(p, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise NetFileError(str(p), None, f"a readable {_noun(what)}", exc.strerror or "an OS error") from None
    if len(data) > limit:
        raise NetFileError(str(p), None, f"{what} of at most {limit} bytes", "a file that grew while read")
    return data


def _noun(what: str) -> str:
    return what[2:] if what.startswith("a ") else what[3:] if what.startswith("an ") else what


def _kind(mode) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def parse_int(text, file, where, what: str, minimum: int = MIN_INT, maximum: int = MAX_INT) -> int:
    """An integer from ASCII decimal text, within ``[minimum, maximum]``.

    ``int()`` alone accepts other scripts' digits (``'٣'`` is 3), underscores
    and numbers of any length; this accepts none of them.
    """
    s = text.strip() if isinstance(text, str) else text
    if not isinstance(s, str) or not _ASCII_INT.fullmatch(s):
        raise NetFileError(file, where, f"{what} as decimal ASCII digits", excerpt(text))
    if len(s.lstrip("+-")) > MAX_INT_DIGITS:
        raise NetFileError(file, where, f"{what} within {minimum}..{maximum}",
                           f"an integer of {len(s.lstrip('+-'))} digits")
    return check_int(int(s), file, where, what, minimum, maximum)


def check_int(value: int, file, where, what: str, minimum: int = MIN_INT, maximum: int = MAX_INT) -> int:
    """``value`` itself when ``minimum <= value <= maximum``, else :class:`NetFileError`."""
    if not minimum <= value <= maximum:
        digits = len(str(abs(value))) if abs(value) < 10**MAX_INT_DIGITS else None
        found = str(value) if digits is not None else f"an integer of more than {MAX_INT_DIGITS} digits"
        raise NetFileError(file, where, f"{what} within {minimum}..{maximum}", found)
    return value


def check_name(name: str, file, where, what: str = "a name") -> str:
    """Refuse names that no generated artefact could carry faithfully.

    Control characters, lone surrogates and names beyond :data:`MAX_NAME_CHARS`
    are refused; everything else is kept (generated files map or escape it).
    """
    if len(name) > MAX_NAME_CHARS:
        raise NetFileError(file, where, f"{what} of at most {MAX_NAME_CHARS} characters",
                           f"{len(name)} characters")
    m = _CONTROL.search(name)
    if m:
        raise NetFileError(file, where, f"{what} without control characters or lone surrogates",
                           f"character U+{ord(m.group()):04X} in {excerpt(name)}")
    return name


def excerpt(value, limit: int = EXCERPT_CHARS) -> str:
    """A short, printable quotation of user data for an error message."""
    if isinstance(value, str) and value.isprintable():  # the common case, quick: readers
        return repr(value if len(value) <= limit else value[:limit] + "…")  # quote every id
    s = value if isinstance(value, str) else repr(value)
    s = _CONTROL.sub("?", s)
    s = "".join(c if c.isprintable() else "?" for c in s)
    if len(s) > limit:
        s = s[:limit] + "…"
    return repr(s)
