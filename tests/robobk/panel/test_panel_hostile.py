"""A hostile client against the panel's app, in this process: the real session (net,
supervisor, feeding actions, the ideal plant at 50x) behind the real Starlette app, called
over ASGI — fast enough to name as the killing tests of the mutation catalogue."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest

from robobk.panel.app import MAX_BODY, create_app
from robobk.panel.assembly import assemble
from robobk.panel.config import Connections
from robobk.panel.gate import Gate
from robobk.panel.session import PanelSession

A = "a" * 32           # the controlling page's secret id
B = "b" * 32           # another client on the network


def _run(coro):
    with ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coro).result()


@pytest.fixture
def panel(tmp_path):
    s = PanelSession(assemble(plant="ideal", bites=1, log_path=tmp_path / "log.jsonl"),
                     time_scale=50.0)
    s.start()
    app = create_app(s)
    yield s, app
    s.shutdown()


def _calls(app, *reqs):
    """Run ``(method, path, body, client)`` requests in order; their (status, JSON)."""
    async def go():
        async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app),
                                     base_url="http://127.0.0.1:8321") as c:
            out = []
            for method, path, body, client in reqs:
                h = {"Content-Type": "application/json"}
                if client is not None:
                    h["X-Robobk-Client"] = client
                r = await c.request(method, path, content=json.dumps(body or {}), headers=h)
                out.append((r.status_code, r.json(), r.text))
            return out
    return _run(go())


def test_no_client_sees_another_clients_id_nor_acts_with_a_guessable_one(panel):
    s, app = panel
    (st1, fired, _), (_, state, text), (_, rel, _), (st4, anon, _), (st5, api, _), \
        (st6, stop, _) = _calls(
            app, ("POST", "/api/events", {"signal": "u1"}, A),
            ("GET", "/api/state", None, B),
            ("POST", "/api/control", {"action": "release"}, B),      # not B's seat to let go
            ("POST", "/api/events", {"signal": "u10"}, None),
            ("POST", "/api/events", {"signal": "u10"}, "api"),
            ("POST", "/api/events", {"signal": "u8"}, None))          # anyone may Stop
    assert st1 == 200 and fired["outcome"] == "fired"
    assert A not in text and state["controlled"] is True and state["you"]["controlling"] is False
    assert s.seat.holder == A and rel["controlling"] is False and A not in json.dumps(rel)
    assert st4 == 403 and st5 == 403 and "at least 16 characters" in api["reason"]
    assert st6 == 200 and stop["place"] == "X8"
    logged = [json.loads(x) for x in Path(s.asm.log_path).read_text().splitlines()]
    assert not any(A in json.dumps(r) for r in logged)          # the log shows a digest only


def test_the_caregivers_release_needs_a_confirmation(panel):
    s, app = panel
    out = _calls(app, ("POST", "/api/events", {"signal": "u8"}, A),
                 ("POST", "/api/events", {"signal": "u9"}, A),
                 ("POST", "/api/events", {"signal": "u9", "confirm": "yes"}, A),
                 ("POST", "/api/events", {"signal": "u9", "confirm": True}, A))
    assert [o[0] for o in out] == [200, 428, 428, 200]
    assert "confirm" in out[1][1]["reason"] and out[3][1]["place"] == "X9"


def test_a_seat_let_go_near_the_face_pauses_the_arm(panel):
    s, app = panel
    out = _calls(app, ("POST", "/api/events", {"signal": "u1"}, A),
                 ("POST", "/api/control", {"action": "release"}, A))
    assert out[1][1]["controlling"] is False
    assert s.wait_for(lambda st: st["place"] == "X9", 30.0), s.state()["place"]
    logged = [json.loads(x) for x in Path(s.asm.log_path).read_text().splitlines()]
    pause = [r for r in logged if r["kind"] == "fire" and r["event"]["source"] == "panel:heartbeat"]
    assert pause and pause[0]["transition"] == "u10_X4_X9"
    assert pause[0]["event"]["data"] == {"released": True}
    assert s.state()["screen"]["why"] == "the screen in control let go of the arm"


def _asgi_post(app, chunks, headers=()):
    """POST /api/events with ``chunks`` as the body, pulled one receive() at a time; the
    status and how many chunks the app pulled."""
    pulled = []
    sent = []
    it = iter(chunks)

    async def receive():
        chunk = next(it, None)
        if chunk is None:
            return {"type": "http.request", "body": b"", "more_body": False}
        pulled.append(len(chunk))
        return {"type": "http.request", "body": chunk, "more_body": True}

    async def send(msg):
        sent.append(msg)

    scope = {"type": "http", "method": "POST", "path": "/api/events", "raw_path": b"/api/events",
             "query_string": b"", "scheme": "http", "server": ("127.0.0.1", 8321),
             "client": ("127.0.0.1", 5000), "http_version": "1.1", "root_path": "",
             "headers": [(b"host", b"127.0.0.1:8321"), (b"content-type", b"application/json"),
                         *headers]}
    _run(app(scope, receive, send))
    status = next(m["status"] for m in sent if m["type"] == "http.response.start")
    return status, len(pulled)


def test_an_oversized_body_is_refused_while_it_is_read(panel):
    s, app = panel
    kib = 1024
    status, pulled = _asgi_post(app, (b"x" * kib for _ in range(2000)))       # chunked, 2 MB
    assert status == 413 and pulled <= MAX_BODY // kib + 1
    status, pulled = _asgi_post(app, (b"x" * kib for _ in range(2000)),
                                headers=[(b"content-length", str(300 << 20).encode())])
    assert status == 413 and pulled == 0                     # announced: refused unread
    status, _ = _asgi_post(app, [b'{"signal": "u8"}'])
    assert status == 200


class Sock:
    """A transport as the gate sees one: closed on abort; a websocket once upgraded."""

    def __init__(self):
        self.closed, self.ws = False, False

    def get_protocol(self):
        return "ws" if self.ws else self

    def is_closing(self):
        return self.closed

    def abort(self):
        self.closed = True


def test_the_gate_keeps_the_newest_connection_and_closes_slow_ones():
    t = [0.0]
    g = Gate(Connections(max_open=16, reserve_fds=64, slow_client_s=5.0), clock=lambda: t[0],
             nofile=1024)
    assert g.max_open == 16
    assert Gate(Connections(max_open=256, reserve_fds=64), nofile=200).max_open == 136
    socks = [Sock() for _ in range(40)]
    socks[0].ws = True                                   # a page's live socket
    for k in socks:
        g.admit(k, k)
        t[0] += 0.01
    assert g.open_count == 16
    assert not socks[0].closed and not socks[-1].closed  # the newest (a Stop) is kept
    assert sum(k.closed for k in socks) == 40 - 16
    t[0] += 6.0                                          # silent past slow_client_s
    g.active(socks[-1])
    g.sweep()
    assert [k for k in socks if not k.closed] == [socks[0], socks[-1]]


def test_camera_streams_share_the_websockets_half_and_never_keep_a_stop_out():
    """A camera stream is a long-lived HTTP answer: not swept as a slow client, counted with
    the websockets against half the bound, and closed (the oldest first) for a newcomer."""
    from types import SimpleNamespace

    t = [0.0]
    g = Gate(Connections(max_open=16, reserve_fds=64, slow_client_s=5.0), clock=lambda: t[0],
             nofile=1024)
    g.websockets = 5
    for _ in range(3):                                   # the pages' camera views
        assert g.stream_ok()
        g.streams += 1
    assert not g.stream_ok() and not g.websocket_ok()    # 5 + 3 = half of 16
    streams = [Sock() for _ in range(3)]
    for k in streams:
        k.cycle = SimpleNamespace(response_started=True, response_complete=False)
        g.admit(k, k)
    silent = Sock()
    silent.cycle = SimpleNamespace(response_started=True, response_complete=True)
    g.admit(silent, silent)                              # answered, then silent: a slow client
    t[0] += 6.0
    g.sweep()
    assert not any(k.closed for k in streams) and silent.closed
    others = [Sock() for _ in range(13)]
    for k in others:
        g.admit(k, k)
    stop = Sock()
    g.admit(stop, stop)                                  # over the bound: a Stop comes in
    assert not stop.closed and streams[0].closed


def _wait(s, place, timeout=30.0):
    assert s.wait_for(lambda st: st["place"] == place, timeout), (place, s.state()["place"])


def test_the_meal_ends_after_its_bites_and_done_eating_ends_it_early(panel):
    s, app = panel                                     # a meal of one bite
    post = lambda sig: _calls(app, ("POST", "/api/events", {"signal": sig}, A))[0]
    done = lambda: _calls(app, ("POST", "/api/meal", {"action": "done"}, A))[0]
    beat = lambda: s.seat.beat(A)
    assert post("u1")[0] == 200
    while not s.wait_for(lambda st: st["place"] == "X6", 0.2):
        beat()                                         # the page's heartbeat
    assert post("u6")[0] == 200                        # the bite is taken
    _wait(s, "X0")
    st = s.state()
    assert st["bites_delivered"] == 1 and st["meal_finished"] and not st["done_eating"]
    # Start meal on a finished meal begins a new one: never "2 of 1"
    assert post("u1")[0] == 200
    assert s.state()["bites_delivered"] == 0 and not s.state()["meal_finished"]
    while not s.wait_for(lambda st: st["place"] == "X6", 0.2):
        beat()
    assert s.state()["done_eating"]
    assert done()[0] == 200                            # at the mouth: retract, then park
    _wait(s, "X0")
    st = s.state()
    assert st["bites_delivered"] == 0 and st["meal_finished"]
    assert done()[0] == 409                            # nothing to end in X0
    # mid-meal: pause, then the end of the meal while paused (home)
    assert post("u1")[0] == 200
    assert s.state()["bites_delivered"] == 0
    assert done()[0] == 200
    _wait(s, "X0")
    logged = [json.loads(x) for x in Path(s.asm.log_path).read_text().splitlines()]
    trail = [r["transition"] for r in logged if r["kind"] == "fire"]
    assert trail[-2:] in ([f"u10_{p}_X9", f"u10_X9_X0_from_{p}"] for p in ("X1", "X2", "X3")), \
        trail[-4:]
    assert trail.count("u6_X6_X7") == 2 and trail.count("u10_X7_X0") == 2
