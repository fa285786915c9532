"""Who may talk to the panel: loopback by default, a pairing token for anything else.

Bound to a loopback address (the default, 127.0.0.1) the panel serves this machine only:
the ``Host`` header must name a loopback host (a web page elsewhere cannot reach it by
DNS rebinding).  Bound to any other address it requires the pairing token printed in the
terminal from every client, loopback included: ``Authorization: Bearer <token>``, or the
cookie set by opening the printed URL (``/?token=<token>``); tokens are compared in
constant time.  Without it every request but the pairing page (``/login``) is answered
401 — the arm never moves.

Always: a websocket's ``Origin``, and the ``Origin`` of a request that changes
something, must be the panel's own; such a request must be JSON (a cross-site form
cannot send it without a preflight the panel never grants).

Examples
--------
>>> g = Guard(token="s3cret")
>>> g.token_ok("s3cret"), g.token_ok("guess"), g.token_ok(None)
(True, False, False)
>>> Guard().token is None and Guard.is_loopback("127.0.0.1") and not Guard.is_loopback("0.0.0.0")
True
"""

from __future__ import annotations

import hmac
import ipaddress
import json
import secrets
from http.cookies import SimpleCookie
from urllib.parse import parse_qs

__all__ = ["Guard", "GuardMiddleware", "COOKIE", "new_token"]

COOKIE = "robobk_panel"
OPEN_PATHS = ("/login",)
PAIR_PATH = "/api/pair"         # POST {"code": "123456"} (or {"token": ...}): the cookie
#: the cookie lasts this long (Chromium's most): a paired device stays paired across restarts
COOKIE_MAX_AGE_S = 400 * 24 * 3600
UNSAFE = ("POST", "PUT", "PATCH", "DELETE")


def new_token() -> str:
    return secrets.token_urlsafe(24)


class Guard:
    """The access rules (see the module notes); ``token=None`` is loopback mode."""

    def __init__(self, token: str | None = None, port: int | None = None, codes=None):
        self.token = token
        self.port = port
        self.codes = codes          # robobk.panel.pairing.PairingCodes, or None

    @staticmethod
    def is_loopback(host: str) -> bool:
        if host in ("localhost",):
            return True
        try:
            return ipaddress.ip_address(host.strip("[]")).is_loopback
        except ValueError:
            return False

    def token_ok(self, given) -> bool:
        if self.token is None:
            return True
        if not isinstance(given, str):
            return False
        return hmac.compare_digest(given.encode("utf-8", "replace"), self.token.encode())

    def host_ok(self, host_header: str | None) -> bool:
        if self.token is not None:
            return True             # the token protects; any name of this machine will do
        if not host_header:
            return False
        host = host_header.rsplit(":", 1)[0] if not host_header.endswith("]") else host_header
        return self.is_loopback(host)

    def presented(self, headers: dict) -> str | None:
        auth = headers.get("authorization", "")
        if auth[:7].lower() == "bearer ":
            return auth[7:].strip()
        raw = headers.get("cookie")
        if raw:
            c = SimpleCookie()
            try:
                c.load(raw)
            except Exception:
                return None
            if COOKIE in c:
                return c[COOKIE].value
        return None


def _headers(scope) -> dict:
    out = {}
    for k, v in scope.get("headers", []):
        out[k.decode("latin-1").lower()] = v.decode("latin-1")
    return out


class GuardMiddleware:
    """ASGI middleware applying a :class:`Guard` to every HTTP request and websocket."""

    def __init__(self, app, guard: Guard):
        self.app = app
        self.guard = guard

    async def __call__(self, scope, receive, send):
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        g = self.guard
        h = _headers(scope)
        ws = scope["type"] == "websocket"
        path = scope.get("path", "")
        method = scope.get("method", "GET")
        if not g.host_ok(h.get("host")):
            return await self._deny(scope, receive, send, 403, "this panel serves its own machine only "
                                    "(expected a loopback Host)")
        if g.token is not None and path == PAIR_PATH and method == "POST" and not ws:
            return await self._pair_code(receive, send)
        if g.token is not None and not (path in OPEN_PATHS and method == "GET"):
            qs = parse_qs(scope.get("query_string", b"").decode("latin-1"))
            given = qs.get("token", [None])[0]
            if path == "/" and given is not None and not ws:
                if g.token_ok(given):
                    return await self._pair(send, given)
                return await self._deny(scope, receive, send, 401, "wrong pairing token")
            if not g.token_ok(g.presented(h)):
                return await self._deny(scope, receive, send, 401, "pairing token required: open the URL "
                                        "printed in the terminal, or send Authorization: Bearer "
                                        "<token>")
        origin = h.get("origin")
        if (ws or method in UNSAFE) and origin is not None:
            host = h.get("host", "")
            if origin not in (f"http://{host}", f"https://{host}"):
                return await self._deny(scope, receive, send, 403, f"origin {origin!r} is not this panel's")
        if not ws and method in UNSAFE:
            ctype = h.get("content-type", "").split(";")[0].strip().lower()
            if ctype != "application/json":
                return await self._deny(scope, receive, send, 415, "expected Content-Type: application/json")
        return await self.app(scope, receive, send)

    def _cookie(self, token) -> tuple[bytes, bytes]:
        return (b"set-cookie", f"{COOKIE}={token}; Path=/; HttpOnly; SameSite=Strict; "
                               f"Max-Age={COOKIE_MAX_AGE_S}".encode())

    async def _pair(self, send, token):
        await send({"type": "http.response.start", "status": 303, "headers": [
            (b"location", b"/"), (b"cache-control", b"no-store"), self._cookie(token)]})
        await send({"type": "http.response.body", "body": b""})

    async def _pair_code(self, receive, send):
        """``POST /api/pair``: a pairing code (or the token) for the cookie; 1 KB at most."""
        body = b""
        while True:
            msg = await receive()
            body += msg.get("body", b"")
            if len(body) > 1024 or not msg.get("more_body"):
                break
        try:
            data = json.loads(body) if len(body) <= 1024 else None
        except ValueError:
            data = None
        data = data if isinstance(data, dict) else {}
        g = self.guard
        ok = (g.codes is not None and "code" in data and g.codes.redeem(data["code"])) or (
            "token" in data and g.token_ok(data["token"]))
        status = 200 if ok else 401
        out = json.dumps({"paired": True} if ok else {
            "error": "wrong or used pairing code: expected the six digits the robot's terminal "
                     "shows now"}).encode()
        headers = [(b"content-type", b"application/json"), (b"cache-control", b"no-store"),
                   (b"content-length", str(len(out)).encode())]
        if ok:
            headers.append(self._cookie(g.token))
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": out})

    async def _deny(self, scope, receive, send, status, message):
        body = json.dumps({"error": message}).encode()
        headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
        if status == 401:
            headers.append((b"www-authenticate", b'Bearer realm="robobk"'))
        if scope["type"] == "websocket":
            await receive()                      # the websocket.connect message
            if "websocket.http.response" in scope.get("extensions", {}):
                await send({"type": "websocket.http.response.start", "status": status,
                            "headers": headers})
                await send({"type": "websocket.http.response.body", "body": body})
            else:
                await send({"type": "websocket.close", "code": 1008})
            return
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": body})
