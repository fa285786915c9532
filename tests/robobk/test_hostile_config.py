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
