"""The panel's access rules (robobk/panel/security.py) on its ASGI middleware alone: no
server, no browser."""

from __future__ import annotations

import asyncio
from concurrent.futures import ThreadPoolExecutor

from robobk.panel.security import Guard, GuardMiddleware


def _run(coro):
    """Run ``coro`` to its end on a new event loop in a thread of its own, so an event loop
    another test left running in this thread (a browser driven synchronously) is no matter."""
    with ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coro).result()


def _call(guard, method="POST", host="127.0.0.1:8321", origin=None, ws=False,
          ctype="application/json"):
    """The status the middleware answers, or 200 when it let the request through."""
    reached = []

    async def app(scope, receive, send):
        reached.append(scope)

    headers = [(b"host", host.encode())]
    if origin is not None:
        headers.append((b"origin", origin.encode()))
    if ctype:
        headers.append((b"content-type", ctype.encode()))
    scope = {"type": "websocket" if ws else "http", "path": "/ws" if ws else "/api/events",
             "method": method, "headers": headers, "query_string": b""}
    sent = []

    async def receive():
        return {"type": "websocket.connect"} if ws else {"type": "http.request", "body": b""}

    async def send(msg):
        sent.append(msg)

    _run(GuardMiddleware(app, guard)(scope, receive, send))
    if reached:
        return 200
    start = [m for m in sent if m["type"].endswith("response.start")]
    return start[0]["status"] if start else ("closed" if sent else None)


def test_an_origin_on_another_port_of_this_machine_is_not_the_panel():
    """Another web page served by this machine (another port) is another site: it may not
    post to the panel or open its websocket."""
    g = Guard()
    assert _call(g, origin="http://127.0.0.1:8321") == 200                  # the panel's own page
    assert _call(g) == 200                                                  # no browser: no Origin
    for origin in ("http://127.0.0.1:8000", "http://127.0.0.1", "http://127.0.0.1:83210",
                   "http://localhost:8321", "http://evil.example:8321"):
        assert _call(g, origin=origin) == 403, origin
        assert _call(g, origin=origin, ws=True, method="GET") == "closed", origin
    assert _call(g, origin="http://127.0.0.1:8321", ws=True, method="GET") == 200
    # bound beyond loopback, with the token, the same holds
    t = Guard(token="s3cret")
    auth = "Bearer s3cret"

    def with_token(origin):
        reached = []

        async def app(scope, receive, send):
            reached.append(scope)

        async def receive():
            return {"type": "http.request", "body": b""}

        sent = []

        async def send(msg):
            sent.append(msg)

        scope = {"type": "http", "path": "/api/events", "method": "POST", "query_string": b"",
                 "headers": [(b"host", b"192.0.2.7:8321"), (b"origin", origin.encode()),
                             (b"authorization", auth.encode()),
                             (b"content-type", b"application/json")]}
        _run(GuardMiddleware(app, t)(scope, receive, send))
        return 200 if reached else sent[0]["status"]

    assert with_token("http://192.0.2.7:8321") == 200
    assert with_token("http://192.0.2.7:9000") == 403


def test_a_change_must_be_json_and_the_host_a_loopback_name():
    g = Guard()
    assert _call(g, ctype="text/plain") == 415
    assert _call(g, ctype="") == 415
    assert _call(g, method="GET", ctype="") == 200
    assert _call(g, host="evil.example:8321") == 403
    assert _call(g, host="[::1]:8321", origin="http://[::1]:8321") == 200
