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


def _release_and_home(page, server):
    """The caregiver releases the stop from the page and sends the arm home."""
    button(page, "Release stop").click()
    button(page, "Release the stop").click()
    server.wait(lambda st: st["place"] == "X9", what="the release")
    expect(button(page, "Resume")).to_be_enabled(timeout=WAIT)
    button(page, "Resume").click()
    server.wait(lambda st: st["place"] == "X0", what="home")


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
    _release_and_home(page, srv)


def test_the_page_speaks_the_meal_and_keeps_only_what_is_true(srv, page):
    page.goto(srv.url + "/")
    say, nxt = page.locator("#say"), page.locator("#next")
    expect(say).to_have_text("Ready for the meal", timeout=WAIT)
    expect(nxt).to_contain_text("Press Start meal")
    expect(page.locator("#place-code")).to_have_text("X0")
    # a refusal of the net, in words; gone once it is no longer true (the meal moved on);
    # posted once this screen holds the seat (it claims it over its websocket), else the
    # server refuses the client, not the net
    expect(page.locator("#seat")).to_have_text("This screen controls the arm.", timeout=WAIT)
    page.evaluate("""() => fetch('/api/events', {method: 'POST', body: '{"signal": "u6"}',
        headers: {'Content-Type': 'application/json', 'X-Robobk-Client': robobkPanel.client}})""")
    refusal = page.locator("#refusal")
    expect(refusal).to_have_text("Next bite is not possible now: Ready for the meal.", timeout=WAIT)
    button(page, "Start meal").click()
    expect(refusal).to_be_hidden(timeout=WAIT)
    # the page's own message stays through the meal's changes until dismissed
    page.get_by_role("button", name="Save settings").click()
    message = page.locator("#message")
    expect(message).to_contain_text("only while the arm waits", timeout=WAIT)
    page.wait_for_timeout(1500)
    expect(message).to_be_visible()
    page.get_by_role("button", name="Dismiss").click()
    expect(message).to_be_hidden()
    # Done eating: the arm moves away and parks; the page says the meal is over
    button(page, "Done eating").click()
    expect(say).to_contain_text("The meal is over", timeout=WAIT)
    srv.wait(lambda st: st["place"] == "X0" and not st["moving"], what="parked")
    expect(button(page, "Done eating")).to_be_disabled()
    expect(button(page, "Start meal")).to_be_enabled()


def test_a_phone_shows_status_camera_and_stop_without_scrolling_in_dark_mode(srv, browser):
    ctx = browser.new_context(viewport={"width": 390, "height": 844}, color_scheme="dark",
                              is_mobile=True, has_touch=True)
    try:
        pg = ctx.new_page()
        pg.goto(srv.url + "/")
        expect(pg.locator("#say")).not_to_have_text("Connecting to the robot…", timeout=WAIT)
        for loc in (pg.get_by_role("status"), pg.locator("#camera"), button(pg, "Stop")):
            bb = loc.bounding_box()
            assert bb and bb["y"] >= 0 and bb["y"] + bb["height"] <= 844, bb
        header = pg.locator("header").bounding_box()
        assert header["height"] < 0.25 * 844, header
        assert pg.evaluate("getComputedStyle(document.querySelector('header')).position") != "sticky"
        bg = [int(x) for x in re.findall(r"\d+", pg.evaluate(
            "getComputedStyle(document.body).backgroundColor"))[:3]]
        assert _luminance(bg) < 0.05, bg                  # dark mode followed
    finally:
        ctx.close()


def test_the_person_turns_scanning_on_with_the_switch_alone(srv, page):
    page.goto(srv.url + "/")
    expect(button(page, "Start meal")).to_be_enabled(timeout=WAIT)
    mode = page.get_by_role("button", name="Single-switch mode")
    assert mode.get_attribute("aria-pressed") == "false"
    for _ in range(3):                                 # nothing focused: three short presses
        page.keyboard.press(" ")
    expect(mode).to_have_attribute("aria-pressed", "true")
    expect(page.locator("button.scan")).to_have_count(1)
    assert place(srv) == "X0"                          # the presses chose nothing
    assert page.evaluate("document.activeElement === document.body")
