"""Pairing a phone or a laptop with ``robobk serve --host 0.0.0.0``: the token kept, a short
code to type, the address a phone can reach.

- The **token** (the secret every request needs, :mod:`robobk.panel.security`) is kept in
  ``$XDG_CONFIG_HOME/robobk/panel-token`` (``~/.config/robobk/panel-token``), readable by its
  owner only, and made once: a device paired yesterday (its cookie holds the token) stays
  paired after a restart.  Delete the file to unpair every device.
- A **pairing code** of six digits is printed in the terminal: typed on the pairing page
  (or carried by the printed address's ``#code=`` fragment, which the page reads, posts and
  removes from the address bar and history with ``history.replaceState``; a fragment never
  reaches a server or its logs) it is exchanged for the token's cookie.  A code works once;
  after each use, and after :data:`MAX_TRIES` wrong guesses, a new one is printed.
- The **address**: the machine's address on its network (the one its default route leaves
  from), which a phone can reach; a host name often cannot be resolved there.
- A **QR code** of the address with the code (``http://ADDRESS:PORT/login#code=CODE``,
  :func:`pair_url`) is printed in the terminal with each new code (:func:`qr_terminal`), and
  the caregiver's screen shows the current one (``GET /api/pair/qr.svg``, :func:`qr_svg`,
  for a client already paired): a phone's camera opens it, the page trades the code for
  the cookie and wipes it from the address.  The token itself is never in a QR code.

Examples
--------
>>> codes = PairingCodes(printer=lambda code: None)
>>> len(codes.code), codes.code.isdigit()
(6, True)
>>> c = codes.code
>>> codes.redeem("nope"), codes.redeem(c), codes.redeem(c)
(False, True, False)
>>> pair_url("http://192.0.2.5:8000", "123456")
'http://192.0.2.5:8000/login#code=123456'
>>> qr_svg("http://192.0.2.5:8000/login#code=123456")[:5]
b'<?xml'
"""

from __future__ import annotations

import hmac
import io
import os
import secrets
import socket
import threading
from pathlib import Path

__all__ = ["token_path", "stored_token", "lan_address", "PairingCodes", "MAX_TRIES", "pair_url",
           "qr_terminal", "qr_svg"]

#: wrong codes before the code is replaced (a guesser has 5 in a million per code)
MAX_TRIES = 5


def token_path() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "robobk" / "panel-token"


def stored_token(make) -> tuple[str, Path]:
    """The kept token (made with ``make()`` and written, owner-only, when there is none)."""
    path = token_path()
    try:
        tok = path.read_text(encoding="ascii").strip()
        if len(tok) >= 24:
            return tok, path
    except (OSError, UnicodeDecodeError):
        pass
    tok = make()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="ascii") as fh:
        fh.write(tok + "\n")
    os.chmod(path, 0o600)
    return tok, path


def lan_address(bound: str) -> str:
    """The address to print: ``bound`` itself, or for a wildcard bind the address this
    machine's default route leaves from (no packet is sent), else loopback."""
    if bound not in ("0.0.0.0", "::", ""):
        return bound
    family, probe = ((socket.AF_INET6, "2001:db8::1") if bound == "::" else
                     (socket.AF_INET, "192.0.2.1"))   # documentation addresses: never reached
    try:
        with socket.socket(family, socket.SOCK_DGRAM) as s:
            s.connect((probe, 9))
            return s.getsockname()[0]
    except OSError:
        return "127.0.0.1" if family == socket.AF_INET else "::1"


def pair_url(base: str, code: str) -> str:
    """The address that pairs a device: the code in the fragment (never sent to a server)."""
    return f"{base}/login#code={code}"


def _qr(text: str):
    import segno

    return segno.make(text, error="m")


def qr_terminal(text: str) -> str:
    """``text`` as a QR code of block characters, for a terminal (dark on light)."""
    buf = io.StringIO()
    _qr(text).terminal(out=buf, compact=True, border=2)
    return buf.getvalue()


def qr_svg(text: str) -> bytes:
    """``text`` as a QR code in SVG, titled for screen readers."""
    buf = io.BytesIO()
    _qr(text).save(buf, kind="svg", scale=6, border=4, title="Pairing QR code",
                   desc="Scan with the phone's camera to pair it with the robot's panel")
    return buf.getvalue()


class PairingCodes:
    """The current six-digit code; ``printer(code)`` is told each new one; ``base``: the
    panel's address on its network (``http://ADDRESS:PORT``), for :attr:`url`."""

    def __init__(self, printer, base: str | None = None):
        self.base = base
        self._printer = printer
        self._lock = threading.Lock()
        self._tries = 0
        self.code = ""
        self._new()

    def _new(self) -> None:
        self.code = f"{secrets.randbelow(10 ** 6):06d}"
        self._tries = 0
        self._printer(self.code)

    @property
    def url(self) -> str | None:
        """The current code's pairing address (``None`` without ``base``)."""
        return None if self.base is None else pair_url(self.base, self.code)

    def redeem(self, given) -> bool:
        """True once for the current code; a wrong one counts towards :data:`MAX_TRIES`."""
        with self._lock:
            ok = isinstance(given, str) and hmac.compare_digest(
                given.strip().encode("utf-8", "replace"), self.code.encode())
            if ok:
                self._new()
            else:
                self._tries += 1
                if self._tries >= MAX_TRIES:
                    self._new()
            return ok
