"""The installation's log key: the secret every supervisor log's chain is keyed with.

A log (``robobk-log/3``) chains its records with HMAC-SHA256 under this key
(:mod:`robobk.supervisor.log`), so whoever edits a log and recomputes its chain
without the key is found out by anyone who holds it.  The key lives outside
every log:

* the file ``$ROBOBK_LOG_KEY`` when that variable is set (a path), else
* ``$XDG_CONFIG_HOME/robobk/log.key`` (``XDG_CONFIG_HOME`` absolute), else
* ``~/.config/robobk/log.key``.

The file holds 64 lowercase hex digits (32 random bytes) and a newline, and
must be readable by its owner alone (mode 0600; a key others can read is
refused, as ssh refuses such a private key).  The first log written on an
installation creates it (:func:`load_key` with ``create=True``: directory 0700,
file 0600, ``os.urandom``); reading a log never creates one.

A log names its key by :func:`key_id` (the first 16 hex digits of a SHA-256
of the key, not the key) in its start record, so a reader knows which key to
ask for.  ``docs/supervisor-log.md`` says how to back it up, share and rotate it.
"""

from __future__ import annotations

import hashlib
import os
import re
import stat
from pathlib import Path

from ..errors import DataFileError

__all__ = ["ENV", "KEY_BYTES", "key_path", "load_key", "key_id"]

#: the environment variable naming the key file
ENV = "ROBOBK_LOG_KEY"
KEY_BYTES = 32
_HEX = re.compile(rb"[0-9a-f]{64}\n?")


def key_path() -> Path:
    """Where this installation's log key is (see the module notes)."""
    env = os.environ.get(ENV)
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CONFIG_HOME")
    base = Path(xdg) if xdg and os.path.isabs(xdg) else Path.home() / ".config"
    return base / "robobk" / "log.key"


def key_id(key: bytes) -> str:
    """The key's name in a log: 16 hex digits of SHA-256 over a label and the key."""
    return hashlib.sha256(b"robobk-log-key-id\x00" + key).hexdigest()[:16]


def _bad(path, expected, found):
    raise DataFileError(str(path), None, expected, found)


def _read(p: Path) -> bytes:
    try:
        st = p.stat()
        if not stat.S_ISREG(st.st_mode):
            _bad(p, "a log key file", "not a regular file")
        if st.st_mode & 0o077:
            _bad(p, "a log key file only its owner can read (mode 0600: chmod 600 it)",
                 f"mode {stat.S_IMODE(st.st_mode):04o}")
        if st.st_size > 80:
            _bad(p, "a log key file of 64 hex digits", f"{st.st_size} bytes")
        data = p.read_bytes()
    except OSError as exc:
        _bad(p, "a readable log key file", exc.strerror or type(exc).__name__)
    if not _HEX.fullmatch(data):
        _bad(p, "a log key file of 64 lowercase hex digits (32 bytes) and a newline",
             f"{len(data)} bytes that are not")
    return bytes.fromhex(data[:64].decode("ascii"))


def load_key(create: bool = False) -> bytes | None:
    """This installation's key; ``None`` when there is none and ``create`` is false.

    With ``create`` a missing key is made (32 bytes from ``os.urandom``, written
    0600 in a 0700 directory, never over an existing file).

    Raises
    ------
    DataFileError
        The key file exists but is not a key only its owner can read, or it cannot be created.
    """
    p = key_path()
    if p.exists() or p.is_symlink():
        return _read(p)
    if not create:
        return None
    key = os.urandom(KEY_BYTES)
    tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp")
    try:
        p.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "w", encoding="ascii") as f:
            f.write(key.hex() + "\n")
        os.link(tmp, p)                 # whole or not at all, and never over another key
    except FileExistsError:             # another process made it first: use that one
        return _read(p)
    except OSError as exc:
        _bad(p, "a place to create this installation's log key (set "
             f"{ENV} to a key file path)", exc.strerror or type(exc).__name__)
    finally:
        tmp.unlink(missing_ok=True)
    return key
