"""``robobk simulate`` end to end: summary, log, report, replay, bad input, a failing run."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from robobk.cli import main

MODELS = Path(__file__).resolve().parents[2] / "models"
KEYS = {"bites_delivered", "violations", "sim_time_s", "wall_time_s", "min_mouth_distance_m",
        "peak_speed_near_face_mps", "final_place", "time_per_bite_s", "faults", "safety_verdict"}


def simulate(capsys, *argv):
    code = main(["simulate", *argv])
    out = capsys.readouterr()
    return code, out


@pytest.fixture(scope="module")
def three_bites(tmp_path_factory):
    out = tmp_path_factory.mktemp("meal")
    code = main(["simulate", "--bites", "3", "--json", "--no-camera", "--out", str(out)])
    return code, out


def test_three_bites_complete_without_a_violation(three_bites):
    code, out = three_bites
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert KEYS <= set(s)
    assert s["bites_delivered"] == 3 and s["violations"] == [] and s["final_place"] == "X0"
    assert len(s["time_per_bite_s"]) == 3 and all(20 < x < 60 for x in s["time_per_bite_s"])
    assert s["min_mouth_distance_m"] > 0.02 and s["peak_speed_near_face_mps"] <= 0.05
    assert s["sim_time_s"] > s["wall_time_s"] > 0


AUDITED = ("violations", "violation_counts", "min_mouth_distance_m", "peak_speed_near_face_mps",
           "peak_torque_ratio")


def audit_of(log, capsys):
    code = main(["replay", str(log), "--audit", "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_the_audit_of_the_meal_recomputes_its_summary_from_the_log(three_bites, capsys):
    _, out = three_bites
    s = json.loads((out / "summary.json").read_text())
    code, r = audit_of(out / "log.jsonl", capsys)
    assert code == 0 and r["same_as_run"] and r["chain"]["ended_cleanly"]
    assert r["samples"] > 1000                      # every plant step of three bites
    for k in AUDITED:
        assert r["summary"][k] == s[k], k


def test_the_json_flag_prints_one_object(tmp_path, capsys):
    code, out = simulate(capsys, "--bites", "0", "--json", "--no-camera", "--out", str(tmp_path))
    assert code == 0
    s = json.loads(out.out)
    assert s["bites_delivered"] == 0 and s["final_place"] == "X0" and KEYS <= set(s)
    assert s["ok"] and s["why"].startswith("0 of 0 bites delivered")


def test_the_log_of_the_meal_replays(three_bites, capsys):
    _, out = three_bites
    assert main(["replay", str(out / "log.jsonl"), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["ok"] and r["fired"] >= 3 * 7


def test_a_meal_with_the_camera_reruns_to_the_same_firings(tmp_path, capsys):
    code, out = simulate(capsys, "--bites", "1", "--person", "pause", "--camera",
                         "--out", str(tmp_path))
    # the person paused and never resumed: no bite, not at home, so exit 1, and it says why
    assert code == 1
    assert "final place          X9" in out.out and "pass" in out.out
    assert "FAILED: 0 of 1 bites delivered; ended in X9, not at home (X0)" in out.out
    html = (tmp_path / "summary.html").read_text()
    # three plots, and the annotated camera frames the detectors worked on
    assert html.count('alt="camera ') >= 1
    assert html.count("data:image/png;base64,") == 3 + html.count('alt="camera ')
    assert main(["replay", str(tmp_path / "log.jsonl"), "--rerun"]) == 0
    assert "rerun ok" in capsys.readouterr().out


def test_a_camera_meal_is_rerun_with_the_camera(tmp_path, capsys):
    # the face is found on pixels about half a second later than the simulated sensor finds
    # it: a rerun without the camera would differ at u4
    code, _ = simulate(capsys, "--bites", "1", "--camera", "--out", str(tmp_path))
    assert code == 0
    assert main(["replay", str(tmp_path / "log.jsonl"), "--rerun", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["ok"] and r["mode"] == "rerun" and r["rerun_firings"] == r["firings"] >= 7


def test_a_bad_person_script_is_bad_input_naming_file_and_line(tmp_path, capsys):
    bad = tmp_path / "person_bad.yaml"
    bad.write_text("person:\n  bite_delay_s: 1.0\n  behaviours:\n    - do: dance\n      when: {at_s: 1.0}\n")
    code, out = simulate(capsys, "--person", str(bad), "--no-camera", "--out", str(tmp_path))
    assert code == 2
    assert f"{bad}, line 4" in out.err and "dance" in out.err and "Traceback" not in out.err
    assert not (tmp_path / "summary.json").exists()


def test_a_missing_person_script_is_bad_input(tmp_path, capsys):
    code, out = simulate(capsys, "--person", "nobody", "--no-camera", "--out", str(tmp_path))
    assert code == 2 and "no such file" in out.err


@pytest.mark.parametrize("argv, what", [(["--bites", "-1"], "--bites"),
                                        (["--max-time", "-5"], "--max-time"),
                                        (["--max-time", "nan"], "--max-time"),
                                        (["--meshcat-hold", "-1"], "--meshcat-hold")])
def test_a_negative_count_or_time_is_bad_input(tmp_path, capsys, argv, what):
    code, out = simulate(capsys, *argv, "--no-camera", "--out", str(tmp_path / "run"))
    assert code == 2 and f"{what}: expected" in out.err and "Traceback" not in out.err
    assert not (tmp_path / "run" / "log.jsonl").exists()


def test_a_stand_off_inside_the_keep_out_sphere_is_refused_before_the_run(tmp_path, capsys):
    models = tmp_path / "models"
    shutil.copytree(MODELS, models)
    sc = models / "scenario.yaml"
    assert "stand_off_mm: 67.0" in sc.read_text()
    # 40 mm: the bowl's centre is outside the 20 mm sphere, but its far corner (23.8 mm from
    # the centre, models/robobk.urdf) would be inside
    sc.write_text(sc.read_text().replace("stand_off_mm: 67.0", "stand_off_mm: 40.0"))
    code, out = simulate(capsys, "--bites", "1", "--scenario", str(sc), "--no-camera",
                         "--out", str(tmp_path / "run"))
    assert code == 2 and "feeding.stand_off_mm" in out.err and "keep-out" in out.err


def test_a_bad_scenario_is_bad_input_naming_file_and_line(tmp_path, capsys):
    bad = tmp_path / "scenario.yaml"
    bad.write_text("arm: arm.yaml\nfeeding:\n  stand_off_mm: near\n")
    code, out = simulate(capsys, "--scenario", str(bad), "--no-camera", "--out", str(tmp_path))
    assert code == 2 and f"{bad}, line" in out.err and "Traceback" not in out.err


def test_an_unsafe_run_fails(tmp_path, capsys):
    # P12's speed limit as data, set below the speed the actions slow the spoon to near the face
    cfg = tmp_path / "supervisor.yaml"
    text = (MODELS / "supervisor.yaml").read_text()
    assert "max_speed_near_face_mps: 0.05" in text
    # at the governor's own speed (0.03 m/s; a limit below it is refused before the run) and
    # without the numerical tolerance: the governed approach overshoots it by a hair
    cfg.write_text(text.replace("max_speed_near_face_mps: 0.05", "max_speed_near_face_mps: 0.03")
                   .replace("speed_tol_mps: 0.0001", "speed_tol_mps: 0.0"))
    code, out = simulate(capsys, "--bites", "1", "--config", str(cfg), "--no-camera", "--json",
                         "--out", str(tmp_path / "run"))
    assert code == 1
    s = json.loads(out.out)
    assert s["safety_verdict"] == "fail"
    assert [v["property"] for v in s["violations"]] == ["P12"]
    assert "limit 0.03 m/s" in s["violations"][0]["message"]
    # the plant reports the breach and the supervisor stops the robot
    assert s["final_place"] == "X8" and s["drives_enabled"] is False
    assert [f["event"] for f in s["faults"]] == ["safety_violation"]
    assert s["faults"][0]["data"]["property"] == "P12"
    # the page names the fault: when, what and the monitor's message
    from tests.htmlpage import Page
    faults = Page((tmp_path / "run" / "summary.html").read_text()).rows("faults")
    assert any(r[1] == "P12 violated" and "limit 0.03 m/s" in r[2] for r in faults), faults
    assert any(r[1] == "safety_violation" for r in faults), faults
    # the log alone gives the same verdict and figures (a confirmed failure: exit 1)
    code, r = audit_of(tmp_path / "run" / "log.jsonl", capsys)
    assert code == 1 and r["same_as_run"] and r["verdict"] == r["run_verdict"] == "fail: P12"
    for k in AUDITED:
        assert r["summary"][k] == s[k], k


def _tree(d: Path) -> dict:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("command", ["simulate", "serve"])
@pytest.mark.parametrize("refused", [False, True], ids=["good input", "refused input"])
def test_an_existing_log_is_never_deleted_or_overwritten(tmp_path, capsys, command, refused):
    out = tmp_path / "evidence"
    out.mkdir()
    (out / "log.jsonl").write_text('{"seq": 1, "kind": "start"}\n')
    (out / "notes.txt").write_text("kept\n")
    before = _tree(out)
    argv = {"simulate": ["simulate", "--bites", "0", "--no-camera"],
            # an address that does not resolve: without the log check serve fails at the bind
            "serve": ["serve", "--plant", "ideal", "--http-port", "0",
                      "--host", "no.such.host.invalid"]}[command]
    if refused:
        bad = tmp_path / "supervisor.yaml"
        if command == "simulate":
            bad.write_text((MODELS / "supervisor.yaml").read_text()
                           .replace("estop_pressed: u8", "estop_pressed: u99"))
            argv += ["--config", str(bad)]
        else:
            bad = tmp_path / "panel.yaml"
            bad.write_text((MODELS / "panel.yaml").read_text().replace('{"*": u8}', '{"*": u1}'))
            argv += ["--panel", str(bad)]
    code = main([*argv, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    # the log is named first, whatever else is wrong
    assert f"{out / 'log.jsonl'}" in err and "a new log file" in err and "Traceback" not in err, err
    assert _tree(out) == before


@pytest.mark.parametrize("command", ["simulate", "serve"])
def test_a_refused_input_creates_no_output_directory(tmp_path, capsys, command):
    out = tmp_path / "new"
    bad = tmp_path / "supervisor.yaml"
    bad.write_text((MODELS / "supervisor.yaml").read_text()
                   .replace("estop_pressed: u8", "estop_pressed: u99"))
    pbad = tmp_path / "panel.yaml"
    pbad.write_text((MODELS / "panel.yaml").read_text().replace('{"*": u8}', '{"*": u1}'))
    argv = {"simulate": ["simulate", "--bites", "0", "--no-camera", "--config", str(bad)],
            "serve": ["serve", "--plant", "ideal", "--http-port", "0", "--panel", str(pbad)]}[command]
    code = main([*argv, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and ("event_signals.estop_pressed" in err or "emergency signal" in err), err
    assert not out.exists()


def test_the_meal_page_shows_the_bites_the_states_and_the_log(three_bites):
    """summary.html is a page a caregiver reads: each bite with its time, the time in each
    state, the faults (none here), the plots, and a link to the log that resolves."""
    from tests.htmlpage import Page

    _, out = three_bites
    s = json.loads((out / "summary.json").read_text())
    page = Page((out / "summary.html").read_text())
    bites = page.rows("bites")
    assert [int(r[0]) for r in bites] == [1, 2, 3]
    # delivered when the meal says it was (the summary's time per bite, summed)
    t = 0.0
    for row, dt in zip(bites, s["time_per_bite_s"]):
        t += dt
        assert float(row[1]) == pytest.approx(t, abs=0.1), (bites, s["time_per_bite_s"])
        assert 0 < float(row[2]) < dt                       # the cycle from the scoop
    states = page.rows("states")
    assert [r[0] for r in states] == s["trail"]
    assert sum(float(r[2]) for r in states) == pytest.approx(s["sim_time_s"], abs=0.05 * len(states))
    assert "faults" not in page.tables and page.texts["faults"].startswith("none")
    assert page.images == 3                                 # joints, speed, timeline
    assert "log.jsonl" in page.links and (out / "log.jsonl").is_file()
    figures = dict(page.rows("figures", header=False))
    assert figures["bites delivered"] == "3" and figures["safety verdict"] == "pass"
