"""The web app: the page, the JSON API and the live state over a websocket (Starlette).

=========================  ===============================================================
``GET /``                  the page (``?token=T`` sets the pairing cookie, then redirects)
``GET /login``             the pairing page (the only thing served without the token)
``GET /api/state``         ``{"place", "marking", "bites_delivered", "enabled", "mode", ...}``
``POST /api/events``       ``{"signal": "u1"}`` → the supervisor's answer (fired or rejected)
``GET|PUT /api/settings``  bites, approach speed, stand-off, and their verified limits
``POST /api/control``      ``{"action": "claim"|"release"}``: the one controlling client
``POST /api/meal``         ``{"action": "done"}``: Done eating (the meal ends, the arm parks)
``POST /api/heartbeat``    the controlling client is still there (the page uses the socket)
``GET /api/config``        the controls, single-switch timings, heartbeat period
``GET /api/net.svg``       the net drawn from the net file
``GET /api/camera.jpg``    the latest camera frame with that frame's detections drawn
``GET /api/camera.mjpg``   the camera view as a stream (robobk.panel.stream)
``GET|POST /api/profile``  the person chosen, their settings and meals (robobk.profiles.panel)
``GET /api/pair/qr.svg``   the current pairing code's QR code (bound beyond loopback only)
``WS /ws?client=ID``       state on every change (``&beat=1``: a heartbeat-only socket)
=========================  ===============================================================

The page sends its heartbeats from a dedicated worker (``static/heartbeat.js``) on a socket
of their own, so a busy page (its main thread laying out, decoding the camera view, running
a long script) does not make its client look silent.  The server's own event loop stamps,
every ``EARS_S``, how far it has read its sockets (:meth:`ControlSeat.heard
<robobk.panel.control.ControlSeat.heard>`): a silence is the client's only as far as the
server was listening.

A client names itself with the ``X-Robobk-Client`` header (``?client=`` on the socket);
without one it is ``"api"``.  Commands other than Stop need the control seat
(:class:`~robobk.panel.control.ControlSeat`); any authenticated client can Stop.  Every
command is posted to the net with source ``user:web``; nothing else moves the arm.
Access rules are in :mod:`robobk.panel.security`.
"""

from __future__ import annotations

import asyncio
import contextlib
import hashlib
import json
import time
from importlib import resources

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from .control import HEARTBEAT_S
from .netview import net_svg
from .security import Guard, GuardMiddleware
from .stream import camera_routes
from .settings import apply_settings, current_settings, envelope
from ..profiles.panel import profile_routes

__all__ = ["create_app"]

MAX_BODY = 16 * 1024
HEARTBEAT_MS = round(HEARTBEAT_S * 1000)
EARS_S = 0.05          # the event loop stamps how far it has read its sockets this often


def _static_dir() -> str:
    return str(resources.files("robobk.panel") / "static")


class Hub:
    """Fan the session's states out to every open socket (from the loop thread)."""

    def __init__(self):
        self.loop: asyncio.AbstractEventLoop | None = None
        self.queues: set[asyncio.Queue] = set()

    def publish(self, state: dict) -> None:
        if self.loop is None:
            return
        try:
            self.loop.call_soon_threadsafe(self._push, state)
        except RuntimeError:          # the server's loop is closing
            pass

    def _push(self, state):
        for q in list(self.queues):
            if q.full():
                try:
                    q.get_nowait()
                except asyncio.QueueEmpty:
                    pass
            q.put_nowait(state)


#: the shortest client id that may hold the seat: a secret (the page makes 128 random
#: bits), never shown to another client; a shorter or missing one can watch and Stop only
MIN_CLIENT_ID = 16


def _client(request) -> str | None:
    c = request.headers.get("x-robobk-client")
    return c[:128] if c else None


def client_label(client: str | None) -> str:
    """What the log and the page may show of a client: a digest, never the id itself (the
    id is the client's credential)."""
    if not client:
        return "anonymous"
    return "c-" + hashlib.sha256(client.encode("utf-8", "replace")).hexdigest()[:10]


def _seat_refusal(client: str | None) -> str | None:
    if client is None or len(client) < MIN_CLIENT_ID:
        return (f"view only: expected an X-Robobk-Client id of at least {MIN_CLIENT_ID} "
                f"characters (a secret the client keeps; the page makes one), found "
                f"{'none' if client is None else f'{len(client)} characters'} (any client "
                "can Stop)")
    return None


async def _json_body(request: Request):
    """The JSON object of the request, read at most ``MAX_BODY`` bytes far: a larger body
    (announced, or sent in chunks) is answered 413 without being buffered."""
    too_large = JSONResponse({"error": f"body too large: expected at most {MAX_BODY} bytes"}, 413,
                             headers={"Connection": "close"})
    announced = request.headers.get("content-length")
    if announced is not None:
        if not announced.isdigit():
            return None, JSONResponse({"error": "expected a Content-Length of digits, found "
                                                f"{announced[:20]!r}"}, 400)
        if int(announced) > MAX_BODY:
            return None, too_large
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            return None, too_large
        chunks.append(chunk)
    body = b"".join(chunks)
    try:
        data = json.loads(body or b"{}")
    except (ValueError, RecursionError) as exc:
        return None, JSONResponse({"error": f"expected a JSON object, found invalid JSON "
                                            f"({str(exc)[:80]})"}, 400)
    if not isinstance(data, dict):
        return None, JSONResponse({"error": f"expected a JSON object, found {type(data).__name__}"},
                                  400)
    return data, None


def create_app(session, guard: Guard | None = None, gate=None) -> Starlette:
    """The Starlette app serving ``session`` (a :class:`~robobk.panel.session.PanelSession`);
    ``gate``: the server's :class:`~robobk.panel.gate.Gate` (bounds the websockets too)."""
    guard = guard or Guard()
    hub = Hub()
    cfg = session.config
    svg = net_svg(session.net)
    static = _static_dir()
    with open(f"{static}/index.html", encoding="utf-8") as fh:
        index_html = fh.read()
    # one response carries the page, its style and its script: the socket opens sooner
    for tag, name, wrap in (('<link rel="stylesheet" href="/static/panel.css">', "panel.css", "style"),
                            ('<script src="/static/panel.js"></script>', "panel.js", "script")):
        with open(f"{static}/{name}", encoding="utf-8") as fh:
            index_html = index_html.replace(tag, f"<{wrap}>\n{fh.read()}</{wrap}>")
    with open(f"{static}/login.html", encoding="utf-8") as fh:
        login_html = fh.read()
    session.subscribe(hub.publish)
    seat = session.seat

    def public_config():
        return {
            "controls": [{"id": c.id, "name": c.name, "caregiver": c.caregiver}
                         for c in cfg.controls],
            "stop_control": cfg.stop_control,
            "single_switch": {"scan_s": cfg.single_switch.scan_s,
                              "long_press_s": cfg.single_switch.long_press_s,
                              "select_key": cfg.single_switch.select_key},
            "heartbeat_ms": HEARTBEAT_MS,
            "mode": session.asm.mode,
        }

    async def index(request):
        return HTMLResponse(index_html, headers={"Cache-Control": "no-store"})

    async def login(request):
        return HTMLResponse(login_html)

    def you(client):
        return {"client": client_label(client),
                "controlling": client is not None and seat.controls(client)}

    async def state(request):
        st = session.state()
        st["you"] = you(_client(request))
        return JSONResponse(st)

    async def config(request):
        return JSONResponse(public_config())

    async def refuse(sig, client, reason, status):
        """A click the panel refuses itself: a ``panel`` record, and the reason."""
        await run_in_threadpool(session.note, "refused", signal=str(sig)[:40], source="user:web",
                                client=client, reason=reason)
        return JSONResponse({"outcome": "refused", "reason": reason}, status)

    async def events(request):
        data, err = await _json_body(request)
        if err is not None:
            return err
        sig = data.get("signal")
        cid = _client(request)
        client = client_label(cid)
        if not isinstance(sig, str) or sig not in cfg.signals:
            reason = (f"expected a panel command among {', '.join(sorted(cfg.signals))}, "
                      f"found {str(sig)[:40]!r}")
            return await refuse(sig, client, reason, 400)
        if sig in cfg.caregiver_signals and data.get("confirm") is not True:
            reason = (f"{sig} is the caregiver's alone: expected a confirmed press "
                      '("confirm": true), found none')
            return await refuse(sig, client, reason, 428)
        refusal = None if sig == cfg.stop_signal else _seat_refusal(cid)
        if refusal is not None:
            return await refuse(sig, client, refusal, 403)
        if cid is not None and len(cid) >= MIN_CLIENT_ID:
            seat.beat(cid)
        if sig != cfg.stop_signal and not seat.claim(cid):
            reason = "view only: another client controls the arm (any client can Stop)"
            return await refuse(sig, client, reason, 403)
        await run_in_threadpool(session.before_start, sig)
        rec = await run_in_threadpool(session.command, sig, "user:web", {"client": client})
        return JSONResponse(_answer(session, rec), 200 if rec.get("kind") == "fire" else 409)

    async def meal(request):
        """``{"action": "done"}``: Done eating (the seat's holder; see PanelSession.done_eating)."""
        data, err = await _json_body(request)
        if err is not None:
            return err
        cid = _client(request)
        client = client_label(cid)
        if data.get("action") != "done":
            return JSONResponse({"error": f"action: expected done, found {data.get('action')!r}"},
                                400)
        refusal = _seat_refusal(cid) or (None if seat.claim(cid) else
                                         "view only: another client controls the arm")
        if refusal is not None:
            return await refuse("done", client, refusal, 403)
        rec = await run_in_threadpool(session.done_eating, "user:web", {"client": client})
        if rec.get("event", {}).get("signal") == "done" and rec["kind"] == "reject":
            return JSONResponse({"outcome": "rejected", "reason": "not offered",
                                 "message": "Done eating is not offered now"}, 409)
        ans = _answer(session, rec) if rec.get("marking") else {"outcome": "fired"}
        return JSONResponse(ans, 200 if rec.get("kind") == "fire" else 409)

    async def settings_get(request):
        return JSONResponse({"values": current_settings(session.asm),
                             "limits": envelope(session.asm, cfg)})

    async def settings_put(request):
        data, err = await _json_body(request)
        if err is not None:
            return err
        cid = _client(request)
        client = client_label(cid)
        refusal = _seat_refusal(cid)
        if refusal is not None or not seat.claim(cid):
            return JSONResponse({"ok": False, "reason": refusal
                                 or "view only: another client controls the arm"}, 403)
        def apply():               # in the loop thread: the meal is the loop's
            ok, out = apply_settings(session.asm, cfg, session.sup.place, data)
            session.sup.log.write("panel", session.sup.now(), what="settings", source="user:web",
                                  client=client, ok=ok, asked={
                                      k: v for k, v in data.items()
                                      if isinstance(k, str) and len(k) <= 40
                                      and isinstance(v, (int, float))},
                                  **({"values": out} if ok else {"reason": out}))
            return ok, out

        ok, out = await run_in_threadpool(session.in_loop, apply)
        if not ok:
            return JSONResponse({"ok": False, "reason": out}, 422)
        return JSONResponse({"ok": True, "values": out})

    async def control(request):
        data, err = await _json_body(request)
        if err is not None:
            return err
        cid = _client(request)
        action = data.get("action", "claim")
        if action not in ("claim", "release"):
            return JSONResponse({"error": f"action: expected claim or release, found {action!r}"}, 400)
        refusal = _seat_refusal(cid)
        if refusal is not None:
            return JSONResponse({"controlling": False, "reason": refusal}, 403)
        if action == "release":          # only the holder's own id releases the seat
            seat.release(cid)
            return JSONResponse({"controlling": False, "controlled": seat.current() is not None})
        ok = seat.claim(cid)
        return JSONResponse({"controlling": ok, "controlled": True}, 200 if ok else 409)

    async def heartbeat(request):
        cid = _client(request)
        if _seat_refusal(cid) is None:
            seat.beat(cid)
        return JSONResponse({"ok": True})

    async def net_drawing(request):
        return Response(svg, media_type="image/svg+xml")

    camera, camera_stream, _ = camera_routes(session, gate)

    async def pair_qr(request):
        """The current pairing code as a QR code, for the caregiver's screen (a paired client
        only: the guard answers 401 to any other)."""
        codes = guard.codes
        if codes is None or codes.url is None:
            return JSONResponse({"error": "expected a panel bound beyond loopback (robobk serve "
                                          "--host 0.0.0.0), found no pairing codes: this "
                                          "machine's browser needs none"}, 404)
        from .pairing import qr_svg

        return Response(qr_svg(codes.url), media_type="image/svg+xml",
                        headers={"Cache-Control": "no-store"})

    async def beats(websocket: WebSocket, client: str):
        """A heartbeat-only socket (the page's worker): every message is a beat."""
        try:
            while True:
                await websocket.receive_text()
                seat.beat(client)
        except (WebSocketDisconnect, RuntimeError):
            pass

    async def ws(websocket: WebSocket):
        if gate is not None and not gate.websocket_ok():
            await websocket.close(code=1013)     # try again later: HTTP (a Stop) keeps its room
            return
        if gate is not None:
            gate.websockets += 1
        try:
            await _ws(websocket)
        finally:
            if gate is not None:
                gate.websockets -= 1

    async def _ws(websocket: WebSocket):
        client = (websocket.query_params.get("client") or "")[:128] or None
        if _seat_refusal(client) is not None:
            client = None                         # a view-only socket: it beats for nobody
        await websocket.accept()
        if client is not None:
            seat.beat(client)
        if websocket.query_params.get("beat") == "1":
            if client is None:
                return await websocket.close(code=1008)
            return await beats(websocket, client)
        q: asyncio.Queue = asyncio.Queue(maxsize=4)
        hub.queues.add(q)

        def tagged(st):
            return {"type": "state", **st, "you": you(client)}

        async def sender():
            await websocket.send_json({"type": "hello", "client": client_label(client),
                                       **public_config()})
            await websocket.send_json(tagged(session.state()))
            while True:
                st = await q.get()
                await websocket.send_json(tagged(st))

        task = asyncio.create_task(sender())
        try:
            while True:
                msg = await websocket.receive_json()
                if client is None:
                    continue
                seat.beat(client)
                kind = msg.get("type") if isinstance(msg, dict) else None
                if kind == "claim":
                    seat.claim(client)
                    q.put_nowait(session.state()) if not q.full() else None
        except (WebSocketDisconnect, ValueError, RuntimeError):
            pass
        finally:
            task.cancel()
            hub.queues.discard(q)

    async def ears():
        """Stamp how far the server has read: two ticks back, every message that had reached
        a socket by then has been through its handler (the loop ran all along)."""
        ticks = []
        while True:
            ticks.append(seat.now())
            if len(ticks) > 2:
                seat.heard(ticks.pop(0))
            await asyncio.sleep(EARS_S)

    @contextlib.asynccontextmanager
    async def lifespan(app):
        hub.loop = asyncio.get_running_loop()
        tasks = [hub.loop.create_task(ears())]
        if gate is not None:
            tasks.append(hub.loop.create_task(gate.sweeper()))
        yield
        for task in tasks:
            task.cancel()
        hub.loop = None

    routes = [
        Route("/", index), Route("/login", login),
        Route("/api/state", state), Route("/api/config", config),
        Route("/api/events", events, methods=["POST"]),
        Route("/api/settings", settings_get, methods=["GET"]),
        Route("/api/settings", settings_put, methods=["PUT"]),
        Route("/api/control", control, methods=["POST"]),
        Route("/api/meal", meal, methods=["POST"]),
        Route("/api/heartbeat", heartbeat, methods=["POST"]),
        Route("/api/net.svg", net_drawing), Route("/api/camera.jpg", camera),
        Route("/api/camera.mjpg", camera_stream),
        *profile_routes(session, _json_body, _seat_refusal, seat, _client, client_label),
        Route("/api/pair/qr.svg", pair_qr),
        WebSocketRoute("/ws", ws),
        Mount("/static", StaticFiles(directory=static), name="static"),
    ]
    app = Starlette(routes=routes, lifespan=lifespan)
    app.add_middleware(GuardMiddleware, guard=guard)
    app.state.hub = hub
    return app


def _answer(session, rec: dict) -> dict:
    """The supervisor's record as the API's answer."""
    ev = rec.get("event") or {}
    out = {"signal": ev.get("signal"), "source": ev.get("source"), "marking": rec.get("marking"),
           "place": session.sup.place_of(rec["marking"])
           if rec.get("marking") else None}
    if rec.get("kind") == "fire":
        out.update(outcome="fired", transition=rec.get("transition"))
    elif rec.get("kind") == "reject":
        out.update(outcome="rejected", reason=rec.get("reason"),
                   message=session.refusal_message(rec))
    else:
        out.update(outcome="no answer", reason="the supervisor's loop did not answer in time")
    return out
