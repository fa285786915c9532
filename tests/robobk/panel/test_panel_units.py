"""The panel's parts without a server: its data file, the open-mouth bite."""

from __future__ import annotations

import re

import pytest

from robobk.errors import DataFileError
from robobk.plants import CameraFrame
from robobk.panel.assembly import assemble
from robobk.panel.config import load_panel_config


def test_the_panel_file_is_checked_against_the_net(tmp_path):
    from petri.io import load_net
    from robobk.config.paths import NET_FILE

    net = load_net(NET_FILE)
    cfg = load_panel_config(net=net)
    assert {c.name for c in cfg.controls} >= {"Start meal", "Pause", "Resume", "Next bite", "Stop"}
    bad = tmp_path / "panel.yaml"
    bad.write_text("controls:\n  - {id: go, name: Go, offers: {X42: u1}}\nstop_control: go\n")
    with pytest.raises(DataFileError) as exc:
        load_panel_config(bad, net=net)
    assert "line 2" in str(exc.value) and "X42" in str(exc.value)
    bad.write_text("controls:\n  - {id: go, name: Go, offers: {X0: u1}}\nstop_control: halt\n")
    with pytest.raises(DataFileError, match="line 3"):
        load_panel_config(bad, net=net)
    for rng in ("[80, 45]", "[0, 60]", "[45, .inf]", "[45]", "[1, 199]", "[39, 60]", "[50, 81]"):
        bad.write_text(f"settings:\n  eye_distance_mm: {rng}\n")
        with pytest.raises(DataFileError, match="eye_distance_mm"):
            load_panel_config(bad, net=net)


PANEL = (load_panel_config.__globals__["PANEL_FILE"]).read_text()

# (old, new, fragments of the message): each weakens what the safety case needs of the panel
PANEL_CASES = {
    "Stop posts start": ('offers: {"*": u8}}', 'offers: {"*": u1}}',
                         ["controls.5.offers.*", "the emergency signal 'u8'", "'u1'"]),
    "Stop only in some places": ('offers: {"*": u8}}', 'offers: {X5: u8}}',
                                 ["controls.5.offers", '"*": u8', "X5 only"]),
    "a control posts face located": ("offers: {X6: u6, X10: u7}", "offers: {X6: u6, X10: u7, X4: u4}",
                                     ["controls.3.offers.X4", "not one of the detectors'", "'u4'"]),
    "a control posts feeding position reached": ("X5: u10, X6: u10}", "X5: u5, X6: u10}",
                                                 ["controls.1.offers.X5", "'u5'"]),
    "Stop everywhere posts u5": ('offers: {"*": u8}}', 'offers: {"*": u5}}', ["'u5'", "detectors'"]),
    "no dead-man": ("places: [X4, X5, X6] ", "places: [] ",
                    ["heartbeat.places", "safety.level_places: X4, X5, X6", "without X4, X5, X6"]),
    "dead-man off at the stand-off": ("places: [X4, X5, X6] ", "places: [X4, X5] ",
                                      ["heartbeat.places", "without X6"]),
    "dead-man never fires": ("timeout_s: 1.0 ", "timeout_s: 1.0e+9 ", ["heartbeat.timeout_s", "at most 2", "1000000000.0"]),
    "heartbeat posts bite taken": ("signal: u10\n", "signal: u6\n",
                                   ["heartbeat.signal", "the pause or the emergency signal (u10 or u8)",
                                    "'u6'"]),
    "a long press never stops": ("long_press_s: 1.0 ", "long_press_s: 1.0e+9 ",
                                 ["single_switch.long_press_s", "at most 3", "1000000000.0"]),
    "eye spacing beyond people's": ("eye_distance_mm: [45.0, 80.0]", "eye_distance_mm: [1, 199]",
                                    ["settings.eye_distance_mm", "within 40..80 mm", "[1, 199]"]),
    "the switch may release the stop": ("offers: {X8: u9}, caregiver: true}", "offers: {X8: u9}}",
                                        ["controls.4.offers.X8", "caregiver: true", "'release'"]),
    "a control offered everywhere may release the stop": (
        "offers: {X6: u6, X10: u7}", 'offers: {"*": u6}',
        ["controls.3.offers.*", "caregiver: true", "'next'"]),
    "a misspelt signal": ("X1: u10, X2: u10", "X1: u01, X2: u10",
                          ["controls.1.offers.X1", "a signal of net 'feeding'", "'u01'"]),
}


def _serve(tmp_path, *argv):
    from robobk.cli import main

    # an address that does not resolve: a check that is missing fails at the bind (with
    # another message) instead of serving for ever
    code = main(["serve", "--plant", "ideal", "--http-port", "0", "--host", "no.such.host.invalid",
                 "--out", str(tmp_path / "out"), *argv])
    return code


@pytest.mark.parametrize("case", sorted(PANEL_CASES))
def test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs(tmp_path, capsys, case):
    old, new, fragments = PANEL_CASES[case]
    assert PANEL.count(old) == 1, old
    p = tmp_path / "panel.yaml"
    p.write_text(PANEL.replace(old, new))
    code = _serve(tmp_path, "--panel", str(p))
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("robobk serve: error: ") and str(p) in err and "Traceback" not in err
    assert re.search(r"line \d+", err), err
    for f in fragments:
        assert f in err, (f, err)
    assert not (tmp_path / "out").exists()          # nothing started, no log


@pytest.mark.parametrize("bites, words", [("100000", "within 1..1000"),
                                          ("11", "settings.max_bites")])
def test_serve_bounds_the_bites_like_simulate_and_run(tmp_path, capsys, bites, words):
    code = _serve(tmp_path, "--bites", bites)
    err = capsys.readouterr().err
    assert code == 2 and "--bites" in err and words in err, err
    assert not (tmp_path / "out").exists()


def scripted_mouth(schedule):
    """Ground truth with a centred face and food; the mouth ratio from ``schedule(t)``."""

    def source(t, q):
        return CameraFrame(t, None, {"portions": 5, "bowl_visible": True, "spoon_loaded": True,
                                     "mouth_visible": True, "mouth_px": (320.0, 240.0),
                                     "mouth_distance_m": 0.17, "mouth_W": (0.2474, 0.0, 0.30),
                                     "mouth_open_ratio": schedule(t)})
    return source


def test_the_approach_waits_for_the_open_mouth_and_the_bite_counts_when_it_closes():
    asm = assemble(plant="ideal", bites=1, mouth_open=True)
    sup, plant = asm.supervisor, asm.plant
    cfg = load_panel_config().mouth_open
    mouth = {"open_at": None, "close_at": None}

    def ratio(t):
        if mouth["close_at"] is not None and t >= mouth["close_at"]:
            return 0.03
        if mouth["open_at"] is not None and t >= mouth["open_at"]:
            return 0.6
        return 0.05
    plant.frame_source = scripted_mouth(ratio)
    sup.post("u1", source="user:web")
    assert sup.run(lambda s: s.place == "X4", 60.0)
    t4 = sup.now()
    # the face is centred after the move to `detect` (9.4 s) and 3 s more; without the
    # option the approach starts then; with it and the mouth closed, it does not
    assert not sup.run(lambda s: s.place == "X5", t4 + 20.0)
    assert sup._active["X4"][0].ready is not None          # centred, waiting for the mouth
    mouth["open_at"] = sup.now()
    assert sup.run(lambda s: s.place == "X5", sup.now() + 5.0)
    fired = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert fired["transition"] == "u4_X4_X5" and fired["event"]["data"]["mouth"] == "open"
    assert sup.now() - mouth["open_at"] >= cfg.hold_s - 0.05
    assert sup.run(lambda s: s.place == "X6", sup.now() + 30.0)
    assert asm.meal.bites_delivered == 0
    assert not sup.run(lambda s: s.place == "X7", sup.now() + 3.0)   # open, on the spoon
    mouth["close_at"] = sup.now()
    assert sup.run(lambda s: s.place == "X7", sup.now() + 5.0)
    fired = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert fired["transition"] == "u6_X6_X7" and fired["event"]["source"] == "action:X6"
    assert asm.meal.bites_delivered == 1
    assert sup.run(lambda s: s.place == "X0" and not plant.joint_state().moving, sup.now() + 30.0)
    asm.close()


def test_the_shields_hold_and_resume_inputs_pause_and_confirm_through_the_net():
    from robobk.panel.session import PanelSession

    asm = assemble(plant="ideal", bites=1)
    s = PanelSession(asm, time_scale=20.0)
    s.start()
    try:
        assert s.command("u1")["kind"] == "fire"
        assert s.wait_for(lambda st: st["place"] == "X3", 60.0)
        asm.plant.inject("hold_pressed", source="pin")          # A1, as SerialPlant reports it
        assert s.wait_for(lambda st: st["place"] == "X9" and not st["moving"], 30.0)
        asm.plant.inject("resume_pressed", source="pin")        # A2: the scoop goes on
        assert s.wait_for(lambda st: st["place"] == "X4", 30.0)
    finally:
        s.shutdown()
    fires = [(r["transition"], r["event"]["source"]) for r in asm.supervisor.log.records
             if r["kind"] == "fire"]
    assert ("u10_X3_X9", "plant:hold_pressed") in fires
    assert ("u1_X9_X3", "plant:resume_pressed") in fires
    # from the pause on: the scoop resumed and confirmed, never home
    trail = [t for t, _ in fires]
    assert trail[trail.index("u10_X3_X9"):][:3] == ["u10_X3_X9", "u1_X9_X3", "u3_X3_X4"]


def test_the_persons_eye_spacing_scales_the_distance_the_camera_estimates():
    import cv2
    from skimage import data

    from robobk.panel.settings import apply_settings, current_settings
    from robobk.vision.perception import CameraPerception

    cfg = load_panel_config()
    asm = assemble(plant="ideal", bites=2)
    # on the simulated sensor there is no eye spacing to set: refused, nothing changed
    assert current_settings(asm)["eye_distance_mm"] is None
    ok, why = apply_settings(asm, cfg, "X0", {"eye_distance_mm": 58.0, "bites": 3})
    assert not ok and "simulated sensor" in why and asm.meal.bites == 2
    asm.meal.perception = CameraPerception()              # a meal whose vision reads pixels
    vision = asm.meal.perception.vision
    image = cv2.resize(data.astronaut(), (640, 640))
    before = vision.detector.detect(image, fx=600.0)[0]
    assert current_settings(asm)["eye_distance_mm"] == 63.0
    for bad, words in [(44.0, "expected at least 45"), (81.0, "expected at most 80"),
                       (float("nan"), "expected a number")]:
        ok, why = apply_settings(asm, cfg, "X0", {"eye_distance_mm": bad})
        assert not ok and words in why, why
    assert vision.eye_distance_m == 0.063
    ok, values = apply_settings(asm, cfg, "X0", {"eye_distance_mm": 58.0})
    assert ok and values["eye_distance_mm"] == 58.0
    vision.detector.reset()
    after = vision.detector.detect(image, fx=600.0)[0]
    # the same face, measured again (the detector searches its tiles only on some searches,
    # so its eyes may land a few tenths of a pixel apart): distance × eye spacing in pixels
    # is fx × the eye spacing set, which scales by 58/63
    assert after.eye_px == pytest.approx(before.eye_px, rel=0.02)
    assert after.distance_m * after.eye_px == pytest.approx(
        before.distance_m * before.eye_px * 58.0 / 63.0, rel=1e-6)
    assert after.distance_m == pytest.approx(600.0 * 0.058 / after.eye_px, rel=1e-6)


def test_a_pairing_code_works_once_and_a_guesser_gets_few_tries(tmp_path, monkeypatch):
    from robobk.panel.pairing import MAX_TRIES, PairingCodes, stored_token

    printed = []
    codes = PairingCodes(printed.append)
    first = codes.code
    assert codes.redeem(first) and not codes.redeem(first) and printed == [first, codes.code]
    second = codes.code
    for _ in range(MAX_TRIES):
        assert not codes.redeem("not a code")
    assert codes.code != second and not codes.redeem(second)   # guessed out: a new code
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    made = iter(["t" * 32, "u" * 32])
    tok, path = stored_token(lambda: next(made))
    assert stored_token(lambda: next(made))[0] == tok == "t" * 32     # kept across runs
    assert path == tmp_path / "robobk" / "panel-token" and path.stat().st_mode & 0o077 == 0
