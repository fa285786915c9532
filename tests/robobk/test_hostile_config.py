"""A typo can never switch safety off: every data file is validated before a plant exists.

Items 1, 2 and 9 of the hostile-input report: names the net lacks, safety numbers set to
nothing, NaN/inf and unknown keys in every file type — each refused with exit 2 and a
message naming file, line or key, expected and found, before anything moves.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from robobk.cli import main
from robobk.config.paths import MODELS_DIR

SUPERVISOR = (MODELS_DIR / "supervisor.yaml").read_text()


def edited(tmp_path: Path, name: str, old: str, new: str) -> Path:
    text = (MODELS_DIR / name).read_text() if name != "supervisor.yaml" else SUPERVISOR
    assert re.search(old, text, re.M), old
    p = tmp_path / name
    p.write_text(re.sub(old, new, text, count=1, flags=re.M))
    return p


def simulate(capsys, tmp_path, *argv):
    code = main(["simulate", "--bites", "1", "--no-camera", "--out", str(tmp_path / "run"), *argv])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


# (old, new, fragments of the message)
SUPERVISOR_CASES = {
    # item 1: names the net lacks, an empty e-stop mapping
    "estop to an unknown signal": (r"estop_pressed: u8", "estop_pressed: u99",
                                   ["event_signals.estop_pressed", "emergency signal 'u8'", "'u99'"]),
    "estop ignored": (r"estop_pressed: u8", "estop_pressed: ''",
                      ["event_signals.estop_pressed", "the event ignored"]),
    "stall ignored": (r"stall: u8", "stall: ''", ["event_signals.stall"]),
    "unknown emergency label": (r"emergency_label: u8", "emergency_label: u88",
                                ["supervisor.emergency_label", "signal label of the net", "'u88'"]),
    "misspelt event name": (r"    stall: u8", "    stal: u8",
                            ["event_signals.stal", "a plant event name", "'stal'"]),
    "pause to an unknown signal": (r"pause_requested: u10", "pause_requested: u100",
                                   ["event_signals.pause_requested", "'u100'"]),
    "unknown timeout place": (r"    X6: \{seconds", "    X66: {seconds", ["timeouts.X66", "a place of the net"]),
    "unknown timeout signal": (r"signal: u6\}", "signal: u66}", ["timeouts.X6.signal", "'u66'"]),
    "unknown binding place": (r"  check_invariants: true", "  check_invariants: true\n  bindings: {Y4: scoop}",
                              ["bindings.Y4", "a place of the net"]),
    "unknown supervisor key": (r"  check_invariants: true", "  check_invariant: true",
                               ["unknown key 'check_invariant'"]),
    "period infinite": (r"period_s: 0.02", "period_s: .inf", ["period_s", "a finite number"]),
    # item 2: safety limits set to nothing
    "estop place unknown": (r"estop_place: X8", "estop_place: X99",
                            ["safety.estop_place", "the place the emergency signal 'u8' leads to", "'X99'"]),
    "estop place not the stop": (r"estop_place: X8", "estop_place: X0", ["safety.estop_place"]),
    "no level places": (r"level_places: \[X4, X5, X6\]", "level_places: []", ["level_places"]),
    "unknown level place": (r"level_places: \[X4, X5, X6\]", "level_places: [Y4]",
                            ["level_places", "'Y4'"]),
    "fewer level places": (r"level_places: \[X4, X5, X6\]", "level_places: [X4]",
                           ["level_places", "at least the places the verification assumed", "X5, X6"]),
    "speed limit infinite": (r"max_speed_near_face_mps: 0.05", "max_speed_near_face_mps: .inf",
                             ["max_speed_near_face_mps", "a finite number"]),
    "speed limit weaker": (r"max_speed_near_face_mps: 0.05", "max_speed_near_face_mps: 0.5",
                           ["max_speed_near_face_mps", "at most 0.05", "number 0.5"]),
    "pitch tolerance infinite": (r"pitch_tol_deg: 10.0", "pitch_tol_deg: .inf", ["pitch_tol_deg"]),
    "pitch tolerance weaker": (r"pitch_tol_deg: 10.0", "pitch_tol_deg: 45", ["pitch_tol_deg", "at most 10"]),
    "estop bound infinite": (r"estop_bound_s: 0.05", "estop_bound_s: .inf", ["estop_bound_s"]),
    "speed tolerance infinite": (r"speed_tol_mps: 0.0001", "speed_tol_mps: .inf", ["speed_tol_mps"]),
    "keep-out weaker": (r"keepout_m: 0.02", "keepout_m: 0.001", ["keepout_m", "at least 0.02"]),
    "P12 zone smaller": (r"  near_face_m: 0.10            # P12: within this distance of the mouth \.\.\.\n  max",
                         "  near_face_m: 0.05\n  max", ["safety.near_face_m", "at least 0.1"]),
    "governor zone NaN": (r"  near_face_m: 0.10            # P12: within this distance of the mouth \.\.\.\n  near_face_margin",
                          "  near_face_m: .nan\n  near_face_margin", ["feeding.near_face_m", "a finite number"]),
    "governor zone zero": (r"  near_face_m: 0.10            # P12: within this distance of the mouth \.\.\.\n  near_face_margin",
                           "  near_face_m: 0.0\n  near_face_margin", ["feeding.near_face_m", "more than 0"]),
    "governor zone smaller than P12's": (
        r"  near_face_m: 0.10            # P12: within this distance of the mouth \.\.\.\n  near_face_margin",
        "  near_face_m: 0.05\n  near_face_margin", ["feeding.near_face_m", "covering P12's"]),
    "governed speed above P12's": (r"near_face_speed_mps: 0.03", "near_face_speed_mps: 0.08",
                                   ["feeding.near_face_speed_mps", "within P12's limit"]),
}


@pytest.mark.parametrize("case", sorted(SUPERVISOR_CASES))
def test_a_supervisor_file_that_weakens_safety_is_refused(tmp_path, capsys, case):
    old, new, fragments = SUPERVISOR_CASES[case]
    cfg = edited(tmp_path, "supervisor.yaml", old, new)
    code, err = simulate(capsys, tmp_path, "--config", str(cfg))
    assert code == 2, err
    assert str(cfg) in err and re.search(r", (line \d+|key )", err), err
    for f in fragments:
        assert f in err, (f, err)
    assert not (tmp_path / "run" / "log.jsonl").exists()      # refused before the meal


def test_a_stricter_supervisor_file_is_accepted(tmp_path, capsys):
    cfg = edited(tmp_path, "supervisor.yaml", r"pitch_tol_deg: 10.0", "pitch_tol_deg: 9.0")
    code = main(["simulate", "--bites", "0", "--no-camera", "--config", str(cfg),
                 "--out", str(tmp_path / "run")])
    assert code == 0, capsys.readouterr().err


SCENARIO_CASES = {
    "stand-off NaN": (r"stand_off_mm: 67.0", "stand_off_mm: .nan", ["feeding.stand_off_mm", "a finite number"]),
    "speed infinite": (r"linear_speed_mm_s: 30.0", "linear_speed_mm_s: .inf", ["linear_speed_mm_s"]),
    "direction NaN": (r"approach_direction: \[-1.0, 0.0, 0.0\]", "approach_direction: [-1.0, .nan, 0.0]",
                      ["approach_direction.1", "a finite number"]),
    "unknown key": (r"  elbow: up", "  elbow: up\n  elbows: down", ["unknown key 'elbows'"]),
    "huge integer": (r"fk_configurations: 10000", "fk_configurations: " + "9" * 30, ["an integer"]),
    "an arm file never read": (r"arm: arm.yaml ", "arm: poses.yaml ", ["(arm)", "the arm file the plants read"]),
}


@pytest.mark.parametrize("case", sorted(SCENARIO_CASES))
def test_a_scenario_with_nan_inf_or_unknown_keys_is_refused(tmp_path, capsys, case):
    import shutil

    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    old, new, fragments = SCENARIO_CASES[case]
    text = (models / "scenario.yaml").read_text()
    assert re.search(old, text), old
    (models / "scenario.yaml").write_text(re.sub(old, new, text, count=1))
    code, err = simulate(capsys, tmp_path, "--scenario", str(models / "scenario.yaml"))
    assert code == 2, err
    for f in fragments:
        assert f in err, (f, err)


PERSON_CASES = {
    "unknown key": ("person:\n  bite_delay_s: 1.0\n  mood: happy\n", ["unknown key 'mood'"]),
    "NaN delay": ("person:\n  bite_delay_s: .nan\n", ["bite_delay_s", "a finite number"]),
    "infinite time": ("person:\n  behaviours:\n    - do: estop\n      when: {at_s: .inf}\n", ["a finite number"]),
    "alias bomb": ("a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{n}: &{n} [" + ", ".join([f"*{p}"] * 10) + "]\n" for p, n in zip("abcdefg", "bcdefgh")),
        ["aliases expanded"]),
    "deep nesting": ("person: " + "[" * 500 + "]" * 500 + "\n", ["nested at most"]),
    "recursive alias": ("person: &p {behaviours: [*p]}\n", ["recursive alias"]),
    "place the net lacks": ("person:\n  behaviours:\n    - do: press_estop\n      when: {place: X55}\n",
                            ["line 4 (person.behaviours.0.when.place)", "a place of the net", "'X55'"]),
}


@pytest.mark.parametrize("case", sorted(PERSON_CASES))
def test_a_hostile_person_script_is_refused(tmp_path, capsys, case):
    text, fragments = PERSON_CASES[case]
    p = tmp_path / "person_x.yaml"
    p.write_text(text)
    code, err = simulate(capsys, tmp_path, "--person", str(p))
    assert code == 2, err
    for f in fragments:
        assert f in err, (f, err)


# --------------------------------------------------------------------------------------------
# What runs is what was verified: each configuration below used to be accepted and the meal
# ran.  Each must exit 2 (nothing else), name the key or property it breaks, and build no plant.

ALL_FAULTS_U10 = [(r"emergency_label: u8 ", "emergency_label: u10 ")] + [
    (rf"    {ev}: u8", f"    {ev}: u10") for ev in
    ("estop_pressed", "stall", "limit", "collision", "link_lost", "camera_lost", "safety_violation",
     "fault")]
EVENTS = r"  event_signals:\n"

# file -> [(old regex, new)], fragments of the message
VERIFIED_CASES = {
    "e-stop made a pause": ("supervisor.yaml", ALL_FAULTS_U10,
                            ["supervisor.emergency_label", "reach the e-stop place X8", "'u10'"]),
    "e-stop made a pause, X9 its place": (
        "supervisor.yaml", ALL_FAULTS_U10 + [(r"estop_place: X8", "estop_place: X9")],
        ["safety.estop_place", "reaches from every other place", "'X9'"]),
    "controller alarm starts": ("supervisor.yaml", [(r"    fault: u8", "    fault: u1")],
                                ["event_signals.fault", "emergency signal 'u8'", "'u1'"]),
    "controller reset locates the face": (
        "supervisor.yaml", [(EVENTS, "  event_signals:\n    controller_reset: u4\n")],
        ["event_signals.controller_reset", "'u4'"]),
    "hold button takes the bite": ("supervisor.yaml", [(r"hold_pressed: u10", "hold_pressed: u6")],
                                   ["event_signals.hold_pressed", "pause signal 'u10'", "'u6'"]),
    "pause ignored": ("supervisor.yaml", [(r"pause_requested: u10", "pause_requested: ''")],
                      ["event_signals.pause_requested", "the event ignored"]),
    "move done ends the approach": ("supervisor.yaml", [(EVENTS, "  event_signals:\n    move_done: u5\n")],
                                    ["event_signals.move_done", "an action's own event", "'u5'"]),
    "approach in the e-stop place": (
        "supervisor.yaml", [(r"  check_invariants: true", "  check_invariants: true\n  bindings: {X8: approach_mouth}")],
        ["bindings.X8", "approach_mouth only in X5", "nothing moves in the e-stop place"]),
    "approach in the hold place": (
        "supervisor.yaml", [(r"  check_invariants: true", "  check_invariants: true\n  bindings: {X9: approach_mouth}")],
        ["bindings.X9", "approach_mouth only in X5"]),
    "approach at home": (
        "supervisor.yaml", [(r"  check_invariants: true", "  check_invariants: true\n  bindings: {X0: approach_mouth}")],
        ["bindings.X0", "approach_mouth only in X5"]),
    "retract in the e-stop place": (
        "supervisor.yaml", [(r"  check_invariants: true", "  check_invariants: true\n  bindings: {X8: retract}")],
        ["bindings.X8", "retract only in X7"]),
    "unknown action, bindings not strict": (
        "supervisor.yaml", [(r"  check_invariants: true",
                             "  check_invariants: true\n  strict_bindings: false\n  bindings: {X8: nap}")],
        ["bindings.X8", "a feeding action", "'nap'"]),
    "invariants unchecked": ("supervisor.yaml", [(r"check_invariants: true", "check_invariants: false")],
                             ["supervisor.check_invariants", "expected true"]),
    "period of a second": ("supervisor.yaml", [(r"period_s: 0.02", "period_s: 1.0")],
                           ["supervisor.period_s", "P10", "at most 0.025 s", "1 s"]),
    "a contact limit beyond the verified one": (
        "supervisor.yaml", [(r"  contact_limit_n: 4.0 ", "  contact_limit_n: 9.0 ")],
        ["safety.contact_limit_n", "at most 4", "9.0"]),
    "a bite drop no portion can make": (
        "supervisor.yaml", [(r"    bite_drop_g: 4.0 ", "    bite_drop_g: 8.0 ")],
        ["feeding.load", "bite_drop_g (8) must be at most portion_min_g (5)"]),
    "no load samples": ("supervisor.yaml", [(r"    samples: 3 ", "    samples: 0 ")],
                        ["feeding.load.samples", "at least 1"]),
    "no lost check": ("supervisor.yaml", [(r"approach_lost_checks: 3", "approach_lost_checks: 0")],
                      ["feeding.approach_lost_checks", "at least 1"]),
    "negative lost checks": ("supervisor.yaml", [(r"approach_lost_checks: 3", "approach_lost_checks: -1")],
                             ["feeding.approach_lost_checks", "at least 1"]),
    "a billion lost checks": ("supervisor.yaml", [(r"approach_lost_checks: 3", "approach_lost_checks: 1000000000")],
                              ["feeding.approach_lost_checks", "at most 50"]),
    "lost checks beyond the verified blind time": (
        "supervisor.yaml", [(r"approach_lost_checks: 3", "approach_lost_checks: 20")],
        ["feeding.approach_lost_checks", "at most 1 s approaching without the face", "4 s"]),
    "via beyond the joint limits": (
        "supervisor.yaml", [(r"via_deg: \[-30.0, 110.0, -110.0, 0.0\]", "via_deg: [-30.0, 110.0, -300.0, 0.0]")],
        ["feeding.via_deg.2", "J3 within its limits -155..155 deg", "-300 deg"]),
    "timeout of 1:00": ("supervisor.yaml", [(r"    X6: \{seconds: 30.0, signal: u6\}",
                                             "    X6:\n      seconds: 1:00\n      signal: u6")],
                        ["line 25", "sexagesimal 60", "'1:00'"]),
    "octal retries": ("supervisor.yaml", [(r"scoop_retries: 2", "scoop_retries: 02")],
                      ["as octal", "'02'"]),
    "underscored number": ("supervisor.yaml", [(r"scoop_retries: 2", "scoop_retries: 1_0")],
                           ["underscores", "'1_0'"]),
    "yes for true": ("supervisor.yaml", [(r"check_invariants: true", "check_invariants: yes")],
                     ["true or false", "'yes'"]),
    "no head motion": ("scenario.yaml", [(r"stand_off_mm: 67.0", "stand_off_mm: 45.0"),
                                         (r"head_motion_mm: 12.0", "head_motion_mm: 0")],
                       ["feeding.head_motion_mm", "at least 12 mm", "0 mm"]),
    "approach through the head": (
        "scenario.yaml", [(r"approach_direction: \[-1.0, 0.0, 0.0\]", "approach_direction: [1, 0, 0]")],
        ["feeding.approach_direction", "within 20 deg", "180 deg off"]),
    "approach from above": (
        "scenario.yaml", [(r"approach_direction: \[-1.0, 0.0, 0.0\]", "approach_direction: [0, 0, 1]")],
        ["feeding.approach_direction", "90 deg off"]),
    "spoon pitched a million degrees": ("scenario.yaml", [(r"pitch_deg: 0.0 ", "pitch_deg: 1.0e+6 ")],
                                        ["feeding.pitch_deg", "at most 180"]),
    "spoon pitched 30 degrees": ("scenario.yaml", [(r"pitch_deg: 0.0 ", "pitch_deg: 30.0 ")],
                                 ["feeding.pitch_deg", "within P11's +-10 deg", "30 deg"]),
    "approach faster than P12": ("scenario.yaml", [(r"linear_speed_mm_s: 30.0", "linear_speed_mm_s: 80.0")],
                                 ["feeding.linear_speed_mm_s", "at most 50"]),
    "a spoon bowl of 1 mm": ("robobk.urdf", [(r'<geometry><box size="0.025 0.006 0.040"/></geometry>\n    </collision>',
                                             '<geometry><box size="0.001 0.001 0.001"/></geometry>\n    </collision>')],
                             ["robobk.urdf", "Link_tool", "spoon geometry", "safety.spoon_geometry_sha256"]),
    "net without an e-stop from X5": ("feeding.net.yaml", [(r"- name: u8_X5_X8\n  label: u8\n", "- name: u8_X5_X8\n  label: u88\n")],
                                      ["feeding.net.yaml", "from every other place (P2", "none from X5"]),
    "net where no next bite comes": (
        "feeding.net.yaml", [(r"- name: u7_X7_X1\n  label: u7\n", "- name: u7_X7_X1\n  label: u77\n")],
        ["feeding.net.yaml", "keep P6", "P6 fails"]),
    "net leaving the e-stop for X1": (
        "feeding.net.yaml", [(r"initial: \{X0: 1\}", "- name: u1_X8_X1\n  label: u1\n  inputs: [X8]\n  outputs: [X1]\n"
                                                     "initial: {X0: 1}")],
        ["feeding.net.yaml", "P3"]),
}


def _edit(path: Path, edits):
    text = path.read_text()
    for old, new in edits:
        assert re.search(old, text, re.M), old
        text = re.sub(old, new, text, count=1, flags=re.M)
    path.write_text(text)


@pytest.fixture
def no_plant(monkeypatch):
    """Record every plant a run builds (none may be built for a refused configuration)."""
    import robobk.plants.drake as drake

    built = []

    def spy(self, *a, **k):
        built.append(a)
        raise AssertionError("a plant was built for a configuration that must be refused")

    monkeypatch.setattr(drake.DrakePlant, "__init__", spy)
    return built


@pytest.mark.parametrize("case", sorted(VERIFIED_CASES))
def test_a_configuration_outside_what_was_verified_is_refused_before_any_motion(
        tmp_path, capsys, no_plant, case):
    import shutil

    name, edits, fragments = VERIFIED_CASES[case]
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    _edit(models / name, edits)
    argv = {"supervisor.yaml": ["--config", str(models / name)],
            "feeding.net.yaml": ["--net", str(models / name)]}.get(
        name, ["--scenario", str(models / "scenario.yaml")])
    code, err = simulate(capsys, tmp_path, *argv)
    assert code == 2, err                                   # exit 2, nothing else
    assert "internal error" not in err, err                 # (a built plant raises: see no_plant)
    for f in fragments:
        assert f in err, (f, err)
    assert no_plant == []                                   # no plant was built: nothing moved
    assert not (tmp_path / "run" / "log.jsonl").exists()


def test_the_shipped_bundle_verifies_and_names_every_property():
    from petri.io import load_net

    from robobk.config.bundle import verify_bundle
    from robobk.config.paths import NET_FILE
    from robobk.safety import load_safety_limits
    from robobk.supervisor import load_config

    got = verify_bundle(load_net(NET_FILE), load_config(), load_safety_limits())
    assert got == {p: True for p in ("P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "P9", "P9e")}


@pytest.mark.parametrize("signal", ["u10", "u1", ""])
def test_the_model_checked_is_bound_to_the_configuration(signal):
    """The composed model takes the configuration's mapping: a fault that pauses, starts or is
    ignored fails a property (the table check aside)."""
    from dataclasses import replace

    from petri.io import load_net

    from robobk.config.bundle import verify_bundle
    from robobk.config.paths import NET_FILE
    from robobk.errors import DataFileError
    from robobk.safety import load_safety_limits
    from robobk.supervisor import load_config

    cfg = load_config()
    for ev in ("camera_lost", "limit"):
        cfg = replace(cfg, event_signals={**cfg.event_signals, ev: signal})
        with pytest.raises(DataFileError) as exc:
            verify_bundle(load_net(NET_FILE), cfg, load_safety_limits())
        assert "supervisor.event_signals" in str(exc.value), exc.value
        assert re.search(r"P\d+e? fails: counterexample", str(exc.value)), exc.value


def test_a_huge_yaml_list_is_refused_before_it_is_built(tmp_path, capsys):
    import resource

    big = tmp_path / "big.yaml"
    big.write_text("supervisor: [" + "1," * (8 * 1024 * 1024) + "1]\n")      # 16 MB
    code, err = simulate(capsys, tmp_path, "--config", str(big))
    assert code == 2 and "of at most 1048576 bytes" in err, err
    many = tmp_path / "many.yaml"
    many.write_text("supervisor: [" + "1," * 30_000 + "1]\n")               # 60 KB, 30,000 values
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    code, err = simulate(capsys, tmp_path, "--config", str(many))
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert code == 2 and "at most 20000 values in a document" in err, err
    assert grown_mb < 100, grown_mb


@pytest.mark.parametrize("edit, failing", [
    ("u10", ["P2", "P4", "P8", "P9"]),     # the e-stop made a pause: drives on in X8, faults not stopped
    ("alarm", ["P2", "P4"]),               # a controller alarm mapped to start: stuck mid-move
], ids=["u10", "alarm"])
def test_verify_compose_checks_the_model_the_configuration_makes(tmp_path, capsys, edit, failing):
    text = SUPERVISOR
    if edit == "u10":
        text = text.replace("emergency_label: u8 ", "emergency_label: u10 ")
        for ev in ("estop_pressed", "stall", "limit", "collision", "link_lost", "camera_lost",
                   "safety_violation", "fault"):
            text = text.replace(f"    {ev}: u8", f"    {ev}: u10")
    else:
        text = text.replace("    fault: u8", "    fault: u1")
    cfg = tmp_path / "supervisor.yaml"
    cfg.write_text(text)
    args = ["verify", str(MODELS_DIR / "feeding.net.yaml"), "--compose", str(MODELS_DIR / "plant.net.yaml"),
            "--compose", str(MODELS_DIR / "faults.net.yaml"),
            "--properties", str(MODELS_DIR / "composed.properties.yaml"), "--portions", "1",
            "--out", str(tmp_path / "v")]
    assert main(args) == 0, capsys.readouterr()            # the shipped configuration verifies
    capsys.readouterr()
    code = main(args + ["--config", str(cfg)])
    out, err = capsys.readouterr()
    assert code == 1, err
    got = sorted(re.findall(r"^  (P\d+) +FAILS", out, re.M))
    assert got == failing, out


@pytest.mark.parametrize("case", ["e-stop made a pause", "approach in the e-stop place", "period of a second",
                                  "a spoon bowl of 1 mm"])
def test_robobk_run_refuses_before_it_opens_the_port(tmp_path, capsys, monkeypatch, case):
    """The real-arm runner checks the same bundle first: the port is never opened."""
    import shutil

    import robobk.plants.serial as serial

    opened = []
    monkeypatch.setattr(serial.SerialPlant, "__init__",
                        lambda self, *a, **k: opened.append(a) or (_ for _ in ()).throw(
                            AssertionError("the port was opened")))
    name, edits, fragments = VERIFIED_CASES[case]
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    _edit(models / name, edits)
    argv = (["--config", str(models / name)] if name == "supervisor.yaml"
            else ["--scenario", str(models / "scenario.yaml")])
    code = main(["run", "--port", str(tmp_path / "no-such-port"), *argv])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err and "no-such-port" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert opened == []


@pytest.mark.parametrize("case", ["e-stop made a pause", "controller alarm starts"])
def test_the_campaign_refuses_before_any_scenario(tmp_path, capsys, no_plant, case):
    name, edits, fragments = VERIFIED_CASES[case]
    cfg = tmp_path / "supervisor.yaml"
    cfg.write_text(SUPERVISOR)
    _edit(cfg, edits)
    code = main(["safety", "--scenarios", "2", "--supervisor", str(cfg), "--out", str(tmp_path / "s"),
                 "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "internal error" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert no_plant == []
