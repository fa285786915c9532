"""Stops in a real browser: only the caregiver releases one, a long press always stops.

One ``robobk serve`` (the ideal plant, 8x real time) for the whole module; each test
leaves it where the next can begin (a latched stop is released by the page's caregiver).
"""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from .panel_helpers import serve, user_events

WAIT = 60_000      # ms: a bound that only ends a hang; the server's pace decides


@pytest.fixture(scope="module")
def srv(tmp_path_factory):
    s = serve(tmp_path_factory.mktemp("stops"), time_scale=8.0, bites=2)
    yield s
    s.stop()


def button(page, name):
    return page.get_by_role("button", name=name, exact=True)


def place(server):
    return server.state()["place"]


def _luminance(rgb):
    def lin(c):
        c /= 255
        return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (lin(float(x)) for x in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def _contrast(a, b):
    hi, lo = sorted((_luminance(a), _luminance(b)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


def _bg(locator):
    css = locator.evaluate("b => getComputedStyle(b).backgroundColor")
    return [int(x) for x in re.findall(r"\d+", css)[:3]]


def _to_x8(page, server):
    page.goto(server.url + "/")
    expect(page.locator("#seat")).to_have_text("This screen controls the arm.", timeout=WAIT)
    expect(button(page, "Start meal")).to_be_enabled(timeout=WAIT)
    button(page, "Start meal").click()
    server.wait(lambda st: st["place"] in ("X1", "X2", "X3", "X4", "X5"), what="the meal")
    button(page, "Stop").click()
    server.wait(lambda st: st["place"] == "X8", what="the stop")


def test_only_the_caregiver_releases_a_stop_never_the_switch(srv, page):
    _to_x8(page, srv)
    stop = button(page, "Stop")
    expect(stop).to_be_disabled()
    stopped_bg = _bg(stop)
    page.get_by_role("button", name="Single-switch mode").click()
    # short presses and a long one, a scan period apart: the scan has nothing to offer
    for hold_ms in (50, 50, 1300, 50):
        page.keyboard.down(" ")
        page.wait_for_timeout(hold_ms)
        page.keyboard.up(" ")
        page.wait_for_timeout(700)
        assert place(srv) == "X8"
    assert page.locator("button.scan").count() == 0
    # the API without the confirmation is refused too
    r = srv.post("/api/events", {"signal": "u9"})
    assert r.status_code == 428 and "confirm" in r.json()["reason"]
    page.get_by_role("button", name="Single-switch mode").click()          # scanning off
    # the caregiver: Release stop asks first; Space on the confirmation does not confirm
    button(page, "Release stop").click()
    dialog = page.get_by_role("dialog")
    expect(dialog).to_be_visible()
    button(page, "Release the stop").focus()
    page.keyboard.press(" ")
    page.wait_for_timeout(300)
    assert place(srv) == "X8"
    button(page, "Release the stop").click()
    srv.wait(lambda st: st["place"] == "X9", what="the release")
    assert [s for s, k in user_events(srv.records()) if s == "u9"] == ["u9"]
    # Stop offered again: it looks unlike the Stop that could not stop
    expect(stop).to_be_enabled(timeout=WAIT)
    assert _contrast(_bg(stop), stopped_bg) >= 3.0, (_bg(stop), stopped_bg)
    button(page, "Resume").click()
    srv.wait(lambda st: st["place"] == "X0", what="home")


def test_a_long_press_stops_with_single_switch_mode_off(srv, page):
    page.goto(srv.url + "/")
    expect(button(page, "Start meal")).to_be_enabled(timeout=WAIT)
    assert page.get_by_role("button", name="Single-switch mode").get_attribute("aria-pressed") == "false"
    button(page, "Start meal").click()
    expect(button(page, "Pause")).to_be_enabled(timeout=WAIT)
    before = len(user_events(srv.records()))
    button(page, "Pause").focus()                  # a short Space here would pause
    page.keyboard.down(" ")
    srv.wait(lambda st: st["place"] == "X8", timeout=5, what="the long press's stop")
    page.keyboard.up(" ")
    page.wait_for_timeout(300)
    assert [s for s, k in user_events(srv.records())[before:]] == ["u8"]
