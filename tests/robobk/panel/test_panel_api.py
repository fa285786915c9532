"""The panel's JSON API and its access rules, against ``robobk serve`` over loopback."""

from __future__ import annotations

import re
import socket
import subprocess
import sys

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from .panel_helpers import ROOT, serve, user_events


def test_state_and_events_answer_with_the_net(server):
    st = server.state()
    assert {"place", "marking", "bites_delivered", "enabled", "mode"} <= set(st)
    assert st["place"] == "X0" and st["marking"] == {"X0": 1} and st["mode"] == "sim"
    assert st["enabled"] == ["u1", "u8"]
    r = server.post("/api/events", {"signal": "u2"})        # not a person's command
    assert r.status_code == 400 and "u2" in r.json()["reason"]
    r = server.post("/api/events", {"signal": "u6"})
    assert r.status_code == 409
    assert r.json()["outcome"] == "rejected" and r.json()["reason"] == "not enabled"
    assert r.json()["message"] == "Next bite is not possible now: Ready for the meal."
    assert server.state()["refusal"]["signal"] == "u6"
    r = server.post("/api/events", {"signal": "u1"})
    assert r.status_code == 200 and r.json()["transition"] == "u1_X0_X1"
    assert server.state()["refusal"] is None
    other = server.headers("other-screen")
    r = server.post("/api/events", {"signal": "u10"}, headers=other)
    assert r.status_code == 403 and "view only" in r.json()["reason"]
    r = server.post("/api/events", {"signal": "u8"}, headers=other)   # anyone can Stop
    assert r.json()["outcome"] == "fired" and r.json()["place"] == "X8"
    recs = server.records()
    assert user_events(recs) == [("u6", "reject"), ("u1", "fire"), ("u8", "fire")]
    # the clicks the panel refused itself are in the log too, as panel records
    refused = [(r["signal"], r["client"]) for r in recs if r["kind"] == "panel"]
    assert refused == [("u2", server.label("test")), ("u10", server.label("other-screen"))]


def test_requests_from_elsewhere_are_refused(server):
    h = server.headers()
    bad = [({**h, "Content-Type": "text/plain"}, 415),                 # a cross-site form
           ({**h, "Origin": "http://evil.example"}, 403),              # another site's page
           ({**h, "Host": "evil.example:80"}, 403)]                    # DNS rebinding
    for headers, code in bad:
        r = httpx.post(server.url + "/api/events", content=b'{"signal": "u1"}', headers=headers)
        assert r.status_code == code, (headers, r.text)
    with pytest.raises(InvalidStatus):
        connect(server.url.replace("http", "ws") + "/ws", origin="http://evil.example").close()
    assert server.state()["place"] == "X0"
    assert user_events(server.records()) == []


def test_bound_beyond_loopback_every_client_needs_the_token(tmp_path, page):
    s = serve(tmp_path, "--host", "0.0.0.0")           # reached over 127.0.0.1 only
    try:
        assert s.token and len(s.token) >= 24
        anon = {"Content-Type": "application/json"}
        for path in ("/", "/api/state", "/static/panel.js", "/api/net.svg", "/api/camera.jpg"):
            assert httpx.get(s.url + path, headers=anon).status_code == 401, path
        wrong = {**anon, "Authorization": "Bearer " + "x" * len(s.token)}
        for headers in (anon, wrong):
            r = httpx.post(s.url + "/api/events", json={"signal": "u1"}, headers=headers)
            assert r.status_code == 401 and r.headers["www-authenticate"].startswith("Bearer")
        with pytest.raises(InvalidStatus) as exc:
            connect(s.url.replace("http", "ws") + "/ws").close()
        assert exc.value.response.status_code == 401
        assert httpx.get(s.url + "/login").status_code == 200
        assert httpx.get(s.url + "/?token=guess", follow_redirects=False).status_code == 401
        # the arm never moved: no event reached the net
        assert [r for r in s.records() if r["kind"] in ("fire", "reject")] == []
        assert httpx.get(s.url + "/api/state", headers=s.headers()).json()["place"] == "X0"
        r = httpx.get(s.url + f"/?token={s.token}", follow_redirects=False)
        assert r.status_code == 303
        cookie = r.headers["set-cookie"]
        assert "HttpOnly" in cookie and "SameSite=Strict" in cookie
        assert httpx.get(s.url + "/api/state", cookies=r.cookies).json()["place"] == "X0"
        # the pairing code: printed with the address a phone can reach, used once
        text = "".join(s.lines)
        assert re.search(r"this machine is \d+\.\d+\.\d+\.\d+ on its network", text), text
        code = re.findall(r"pairing code (\d{6})", text)[-1]
        assert httpx.post(s.url + "/api/pair", json={"code": "000000" if code != "000000"
                                                     else "111111"}).status_code == 401
        r = httpx.post(s.url + "/api/pair", json={"code": code})
        assert r.status_code == 200 and "Max-Age=" in r.headers["set-cookie"]
        assert httpx.get(s.url + "/api/state", cookies=r.cookies).json()["place"] == "X0"
        assert httpx.post(s.url + "/api/pair", json={"code": code}).status_code == 401  # once
        fresh = re.findall(r"pairing code (\d{6})", "".join(s.lines))[-1]
        assert fresh != code
        page.goto(s.url + f"/login#code={fresh}")                 # the printed address
        from playwright.sync_api import expect
        expect(page.get_by_role("status")).to_have_text(re.compile("^X0"), timeout=60_000)
        assert page.url == s.url + "/" and fresh not in page.evaluate("location.href")
        page.get_by_role("button", name="Start meal", exact=True).click()
        expect(page.get_by_role("status")).to_have_text(re.compile("^X[1-6] "), timeout=60_000)
    finally:
        s.stop()
    kept = tmp_path / "config" / "robobk" / "panel-token"
    assert kept.read_text().strip() == s.token and kept.stat().st_mode & 0o077 == 0
    again = serve(tmp_path, "--host", "0.0.0.0")                 # the next run: the same token
    try:
        assert again.token == s.token
    finally:
        again.stop()


def test_ctrl_c_ends_the_meal_with_the_drives_off(server):
    server.post("/api/events", {"signal": "u1"})
    server.wait(lambda st: st["moving"], what="a move")
    assert server.stop() == 0
    recs = server.records()
    last = [r for r in recs if r["kind"] == "fire"][-1]
    assert last["event"]["signal"] == "u8" and last["event"]["source"] == "panel:shutdown"
    assert recs[-1]["kind"] == "end" and recs[-1]["plant"]["drives"] is False
    assert re.search(r"meal ended in X8, drives off", "".join(server.lines))


def test_settings_stay_inside_the_verified_envelope(tmp_path):
    server = serve(tmp_path, time_scale=1.0)     # X1-X3 last seconds: the last PUT meets them
    try:
        _settings(server)
    finally:
        server.stop()


def _settings(server):
    got = server.get("/api/settings").json()
    assert got["values"] == {"bites": 2, "approach_speed_mm_s": 30.0, "stand_off_mm": 67.0,
                             "eye_distance_mm": None}         # the simulated sensor: no eyes
    assert got["limits"]["eye_distance_mm"]["min"] == 45.0
    lim = got["limits"]
    assert lim["approach_speed_mm_s"]["max"] == 30.0 and lim["stand_off_mm"]["min"] == 65.8
    for body, words in [({"stand_off_mm": 40}, "keep-out"),
                        ({"approach_speed_mm_s": 45}, "governor"),
                        ({"bites": 0}, "at least 1"), ({"bites": 2.5}, "whole number"),
                        ({"speed": 3}, "expected keys"),
                        ({"eye_distance_mm": 60}, "simulated sensor")]:
        r = httpx.put(server.url + "/api/settings", json=body, headers=server.headers())
        assert r.status_code == 422 and words in r.json()["reason"], (body, r.text)
    r = httpx.put(server.url + "/api/settings", json={"bites": 3, "stand_off_mm": 68.0},
                  headers=server.headers())
    assert r.status_code == 200 and r.json()["values"]["stand_off_mm"] == 68.0
    assert server.state()["bites_requested"] == 3
    logged = [r for r in server.records() if r["kind"] == "panel" and r["what"] == "settings"]
    assert [r["ok"] for r in logged] == [False] * 6 + [True]
    assert logged[-1]["values"]["stand_off_mm"] == 68.0 and "keep-out" in logged[0]["reason"]
    server.post("/api/events", {"signal": "u1"})
    server.wait(lambda st: st["place"] != "X0", what="leaving X0")
    r = httpx.put(server.url + "/api/settings", json={"bites": 4}, headers=server.headers())
    assert r.status_code == 422 and "only while the arm waits" in r.json()["reason"]


@pytest.mark.parametrize("args, words", [
    (["--time-scale", "0"], "--time-scale"),
    (["--http-port", "70000"], "--http-port"),
    (["--bites", "0"], "--bites"),
    (["--host", "no.such.host.invalid"], "--host"),
    (["--camera", "/no/such/video.mp4"], "no such video file"),
    (["--panel", "/no/such/panel.yaml"], "panel.yaml"),
])
def test_bad_options_exit_2_with_one_message(args, words):
    r = subprocess.run([sys.executable, "-m", "robobk.cli", "serve", "--plant", "ideal", *args],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in r.stderr


def test_a_busy_port_exits_2():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        port = s.getsockname()[1]
        r = subprocess.run([sys.executable, "-m", "robobk.cli", "serve", "--plant", "ideal",
                            "--http-port", str(port)], cwd=ROOT, capture_output=True, text=True,
                           timeout=120)
    assert r.returncode == 2 and "expected a free address" in r.stderr, r.stderr


def test_more_idle_sockets_than_the_file_limit_still_let_a_stop_through(tmp_path):
    """300 sockets that send nothing, against a server allowed 256 open files: the gate
    closes the oldest for each new one, and a Stop posted after them is answered."""
    s = serve(tmp_path, time_scale=2.0, nofile=256)
    idle = []
    try:
        assert s.post("/api/events", {"signal": "u1"}).status_code == 200
        host, port = s.url.rsplit("/", 1)[-1].split(":")
        for _ in range(300):
            try:
                idle.append(socket.create_connection((host, int(port)), timeout=0.5))
            except OSError:
                pass
        assert len(idle) >= 250
        r = httpx.post(s.url + "/api/events", json={"signal": "u8"}, headers=s.headers("carer"),
                       timeout=2.0)
        assert r.status_code == 200 and r.json()["place"] == "X8"
    finally:
        for k in idle:
            k.close()
        s.stop()
