"""Two-switch mode in a real browser: Space steps the highlight (no timer), the select key
(``single_switch.select_key``, Enter) chooses it, holding either switch stops, and no press
of either leaves the latched stop or moves the focus."""

from __future__ import annotations

import re

from playwright.sync_api import expect

from .panel_helpers import user_events

WAIT = 60_000


def test_two_switches_step_and_select_and_never_release_a_stop(server, page):
    page.goto(server.url + "/")
    status = page.get_by_role("status")
    expect(status).to_have_text(re.compile(r"^X0"), timeout=WAIT)
    mode = page.get_by_role("button", name="Two-switch mode", exact=True)
    mode.click()
    expect(mode).to_have_attribute("aria-pressed", "true")
    page.evaluate("document.activeElement.blur()")
    scanned = page.locator("button.scan")
    expect(scanned).to_have_text("Start meal")
    page.wait_for_timeout(round(server_scan_s(page) * 1000 * 1.5))
    expect(scanned).to_have_text("Start meal")            # no timer: only the step switch moves it
    page.keyboard.press(" ")
    expect(scanned).not_to_have_text("Start meal")          # stepped to the next enabled control
    while scanned.text_content() != "Start meal":
        page.keyboard.press(" ")
    page.keyboard.press("Enter")                             # the select switch chooses it
    expect(status).to_have_text(re.compile(r"^X[1-6] "), timeout=WAIT)
    assert page.evaluate("document.activeElement === document.body")   # the focus never moved
    page.keyboard.down("Enter")                              # holding the select switch stops
    expect(status).to_have_text(re.compile(r"^X8"), timeout=WAIT)
    page.keyboard.up("Enter")
    for key in (" ", "Enter", " ", "Enter"):                 # in X8: nothing either switch does
        page.keyboard.press(key)                             # leaves it
        page.wait_for_timeout(200)
    page.keyboard.down(" ")
    page.wait_for_timeout(1300)
    page.keyboard.up(" ")
    assert server.state()["place"] == "X8"
    assert [s for s, k in user_events(server.records()) if k == "fire"] == ["u1", "u8"]
    page.reload()                                            # the person's choice is kept
    expect(mode).to_have_attribute("aria-pressed", "true", timeout=WAIT)


def server_scan_s(page) -> float:
    return page.evaluate("window.robobkPanel.config.single_switch.scan_s")
