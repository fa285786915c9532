"""The page in a real browser (Playwright + Debian's Chromium) against ``robobk serve``."""

from __future__ import annotations

import re

from playwright.sync_api import expect

from .panel_helpers import AXE, serve, shipped_heartbeat_s, user_events

WAIT = 90_000      # ms: a bound that only ends a hang; the server's pace decides


def status(page):
    return page.get_by_role("status")


def button(page, name):
    return page.get_by_role("button", name=name, exact=True)


def test_a_whole_two_bite_meal_from_the_browser(tmp_path, page):
    server = serve(tmp_path, time_scale=4.0)      # X6's 30 s timeout: 7.5 s to click Next bite
    try:
        _whole_meal(server, page)
    finally:
        server.stop()


def _whole_meal(server, page):
    page.goto(server.url + "/")
    expect(status(page)).to_have_text(re.compile(r"^X0 "), timeout=WAIT)
    expect(page.locator("#net svg")).to_be_attached()
    expect(page.locator("#place_X0")).to_have_class(re.compile("current"))
    button(page, "Start meal").click()
    for bite in (1, 2):      # X6 waits for the person: the page cannot miss it
        expect(status(page)).to_have_text(re.compile(r"^X6 "), timeout=WAIT)
        expect(page.locator("#place_X6")).to_have_class(re.compile("current"))
        button(page, "Next bite").click()        # the person says the bite is taken
        expect(page.locator("#bites")).to_have_text(str(bite), timeout=WAIT)
    expect(status(page)).to_have_text(re.compile(r"^X0 "), timeout=WAIT)
    st = server.state()
    assert st["bites_delivered"] == 2 and st["place"] == "X0"
    # the page timed its first live state and every firing's arrival (make bench reports them)
    perf = page.evaluate("robobkPanel.perf")
    assert perf["firstState"] > 0
    assert server.stop() == 0
    recs = server.records()
    fires = [r for r in recs if r["kind"] == "fire"]
    assert 1 <= len(perf["latencies"]) <= len(fires)
    assert all(x > -50 for x in perf["latencies"])          # one clock: never before the firing
    assert user_events(recs) == [("u1", "fire"), ("u6", "fire"), ("u6", "fire")]
    trail = [r["transition"] for r in recs if r["kind"] == "fire"]
    assert trail.count("u7_X7_X1") == 1 and trail.count("u10_X7_X0") == 1
    assert trail.count("u4_X4_X5") == 2 and trail.count("u5_X5_X6") == 2
    assert recs[-1]["kind"] == "end"


def test_stop_mid_approach_ends_in_x8_with_the_drives_off(tmp_path, page):
    server = serve(tmp_path, time_scale=2.0)      # the approach (X5) lasts about 3 s here
    try:
        _stop_mid_approach(server, page)
    finally:
        server.stop()


def _stop_mid_approach(server, page):
    page.goto(server.url + "/")
    expect(status(page)).to_have_text(re.compile(r"^X0"), timeout=WAIT)
    stop = button(page, "Stop")            # the largest control (measured before the approach,
    box = stop.bounding_box()              # which lasts only seconds)
    others = [button(page, n).bounding_box() for n in ("Start meal", "Pause", "Next bite")]
    assert all(box["width"] * box["height"] > o["width"] * o["height"] for o in others)
    button(page, "Start meal").click()
    expect(status(page)).to_have_text(re.compile(r"^X5"), timeout=WAIT)
    stop.click()
    expect(status(page)).to_have_text(re.compile(r"^X8 Stopped"), timeout=WAIT)
    st = server.state()
    assert st["place"] == "X8" and st["drives_enabled"] is False and st["moving"] is False
    fires = [r for r in server.records() if r["kind"] == "fire"]
    assert fires[-1]["transition"] == "u8_X5_X8" and fires[-1]["event"]["source"] == "user:web"
    # a refused command says why, on the page
    expect(button(page, "Pause")).to_be_disabled()
    page.evaluate("""() => fetch('/api/events', {method: 'POST', body: '{"signal": "u10"}',
        headers: {'Content-Type': 'application/json', 'X-Robobk-Client': robobkPanel.client}})""")
    expect(page.get_by_role("alert")).to_contain_text("Pause is not possible now", timeout=WAIT)


def test_pause_mid_approach_then_resume_goes_on_without_going_home(tmp_path, page):
    server = serve(tmp_path, time_scale=2.0)      # the approach (X5) lasts about 3 s here
    try:
        _pause_resume_move_away(server, page)
    finally:
        server.stop()


def _pause_resume_move_away(server, page):
    page.goto(server.url + "/")
    # the settings form shows the meal's values; a meal on the simulated sensor has no eye
    # spacing to set, so that field is not offered
    expect(page.get_by_label("Stand-off (mm)")).to_have_value("67", timeout=WAIT)
    expect(page.get_by_label("Eye spacing (mm)")).to_be_hidden()
    button(page, "Start meal").click()
    expect(status(page)).to_have_text(re.compile(r"^X5 "), timeout=WAIT)
    expect(button(page, "Resume")).to_be_disabled()
    expect(page.get_by_label("Stand-off (mm)")).not_to_be_editable()  # locked in motion
    expect(button(page, "Use these settings")).to_be_disabled()
    button(page, "Pause").click()
    expect(status(page)).to_have_text(re.compile(r"^X9 Paused"), timeout=WAIT)
    assert server.state()["moving"] is False
    button(page, "Resume").click()                # the approach goes on from where it stopped
    expect(status(page)).to_have_text(re.compile(r"^X6 "), timeout=WAIT)
    button(page, "Move away").click()             # back to the approach's start, no stop
    expect(status(page)).to_have_text(re.compile(r"^X(7|1|2) "), timeout=WAIT)
    assert server.stop() == 0
    recs = server.records()
    fires = [r for r in recs if r["kind"] == "fire"]
    trail = [r["transition"] for r in fires]
    i = trail.index("u10_X5_X9")
    assert trail[i - 1] == "u4_X4_X5" and trail[i:i + 3] == ["u10_X5_X9", "u1_X9_X5", "u5_X5_X6"]
    # the logged markings from the start of the meal to the move away: home never marked
    j = trail.index("move_away_X6_X7")
    assert [r["marking"].get("X0", 0) for r in fires[:j + 1]] == [0] * (j + 1)
    assert fires[i]["marking"] == {"X9": 1, "from_X5": 1}
    assert [s for s, k in user_events(recs)][:4] == ["u1", "u10", "u1", "move_away"]
    assert all(k == "fire" for s, k in user_events(recs)[:4])


def test_single_switch_scans_the_enabled_controls_and_a_long_press_stops(server, page):
    page.goto(server.url + "/")
    expect(status(page)).to_have_text(re.compile(r"^X0"), timeout=WAIT)
    mode = button(page, "Single-switch mode")
    mode.click()
    expect(mode).to_have_attribute("aria-pressed", "true")
    scanned = page.locator("button.scan")
    expect(scanned).to_have_text("Start meal")
    expect(scanned).not_to_be_focused()          # shown, never focused: the keyboard stays put
    expect(scanned).to_have_text("Stop", timeout=WAIT)       # the highlight moves on by itself
    # ... only over enabled controls: back to Start meal (caught as it arrives, scan_s ahead)
    page.wait_for_function("document.querySelector('button.scan').textContent === 'Start meal'",
                           timeout=WAIT)
    page.keyboard.press(" ")                                  # a short press chooses it
    expect(status(page)).to_have_text(re.compile(r"^X[1-6] "), timeout=WAIT)
    expect(scanned).to_have_text(re.compile("^(Pause|Next bite|Stop)$"))
    page.keyboard.down(" ")                                   # a long press stops
    expect(status(page)).to_have_text(re.compile(r"^X8"), timeout=WAIT)
    page.keyboard.up(" ")
    assert [s for s, k in user_events(server.records())] == ["u1", "u8"]
    page.reload()                                             # the person's choice is kept
    expect(mode).to_have_attribute("aria-pressed", "true", timeout=WAIT)


def test_a_dropped_client_pauses_the_approach(tmp_path, browser):
    s = serve(tmp_path, time_scale=2.0, bites=1)
    try:
        ctx = browser.new_context()
        pg = ctx.new_page()
        pg.goto(s.url + "/")
        expect(pg.locator("#seat")).to_have_text("This screen controls the arm.", timeout=WAIT)
        button(pg, "Start meal").click()
        expect(status(pg)).to_have_text(re.compile(r"^X5"), timeout=WAIT)
        # a page busy 2.5 s with the spoon at the face is not a silent one: its heartbeat
        # comes from a worker, and the arm goes on
        pg.evaluate("() => { const t = performance.now(); while (performance.now() - t < 2500) {} }")
        assert s.state()["place"] in ("X5", "X6")
        ctx.close()                                  # the controlling client goes away
        st = s.wait(lambda st: st["place"] == "X9", what="the pause")
        assert st["moving"] is False
        pause = [r for r in s.records() if r["kind"] == "fire" and r["transition"].startswith("u10")]
        assert len(pause) == 1 and pause[0]["event"]["source"] == "panel:heartbeat"
        assert pause[0]["transition"] in ("u10_X5_X9", "u10_X6_X9")
        assert pause[0]["event"]["data"]["silent_s"] > shipped_heartbeat_s() == 1.0
    finally:
        s.stop()


def test_a_second_screen_views_only_but_can_stop(server, browser):
    a, b = browser.new_context(), browser.new_context()
    try:
        pa, pb = a.new_page(), b.new_page()
        pa.goto(server.url + "/")
        expect(pa.locator("#seat")).to_have_text("This screen controls the arm.", timeout=WAIT)
        pb.goto(server.url + "/")
        expect(pb.locator("#seat")).to_contain_text("View only", timeout=WAIT)
        expect(button(pb, "Start meal")).to_be_disabled()
        r = server.post("/api/events", {"signal": "u1"}, headers=server.headers("intruder"))
        assert r.status_code == 403 and "view only" in r.json()["reason"]
        button(pa, "Start meal").click()
        expect(status(pb)).to_have_text(re.compile(r"^X[1-6] "), timeout=WAIT)
        button(pb, "Stop").click()
        expect(status(pa)).to_have_text(re.compile(r"^X8"), timeout=WAIT)
    finally:
        a.close()
        b.close()


def test_the_page_has_no_serious_accessibility_finding(server, page):
    assert AXE.is_file(), f"{AXE} is missing: run make setup (it fetches axe-core with npm)"
    page.goto(server.url + "/")
    expect(status(page)).to_have_text(re.compile(r"^X0"), timeout=WAIT)
    expect(page.locator("#net svg")).to_be_attached()
    page.add_script_tag(path=str(AXE))
    result = page.evaluate("""async () => await axe.run(document, {
        runOnly: {type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'wcag22aa']}})""")
    bad = [(v["id"], v["impact"], [n["target"] for n in v["nodes"]][:3])
           for v in result["violations"] if v["impact"] in ("serious", "critical")]
    assert bad == [], bad
    assert result["passes"], "axe ran no check"
    # targets of at least 2 cm (CSS cm) and a visible focus ring
    for name in ("Start meal", "Pause", "Resume", "Next bite", "Stop"):
        bb = button(page, name).bounding_box()
        assert bb["width"] >= 75 and bb["height"] >= 75, (name, bb)
    page.keyboard.press("Tab")
    outline = page.evaluate("getComputedStyle(document.activeElement).outlineStyle")
    assert outline != "none"


#: counts the view's pixels in the drawing colour of the person's face (robobk.panel.camera
#: PERSON, pure green; JPEG moves it a little)
PERSON_PIXELS = """() => {
    const img = document.getElementById('camera');
    if (!img.naturalWidth) return -1;
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d'); g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4)
        if (d[i + 1] > 200 && d[i] < 70 && d[i + 2] < 70) n++;
    return n;
}"""


def test_the_page_streams_the_camera_and_marks_the_persons_face(tmp_path, page):
    """The Drake arm's rendered camera on the page as a stream; once the actions' vision has
    found the person in the seat (the face search), the view marks that face."""
    server = serve(tmp_path, "--plant", "drake", time_scale=4.0, bites=1)
    try:
        page.goto(server.url + "/")
        expect(status(page)).to_have_text(re.compile(r"^X0"), timeout=WAIT)
        cam = page.locator("#camera")
        expect(cam).to_have_attribute("src", re.compile(r"/api/camera\.mjpg"))
        page.wait_for_function("document.getElementById('camera').naturalWidth === 640",
                               timeout=WAIT)
        assert page.evaluate(PERSON_PIXELS) < 50       # parked: the person is not judged yet
        button(page, "Start meal").click()
        page.wait_for_function(PERSON_PIXELS.replace("return n;", "return n > 150;"),
                               timeout=WAIT, polling=100)
        assert server.state()["place"] in ("X4", "X5", "X6"), server.state()["place"]
    finally:
        server.stop()
