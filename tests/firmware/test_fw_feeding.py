"""`robobk run --port sim`: a whole feeding cycle on the simulated firmware, Drake as the twin.

At default settings: the firmware runs in lockstep with the plant, so every time limit is
simulated time and a loaded host only makes the meal take longer.  It is the end-to-end
proof that the supervisor, SerialPlant, the link, the protocol and the firmware work
together, and that the governed approach, run by the firmware's look-ahead planner, keeps
the spoon under P12's speed with the simulation's own governor.
"""

from __future__ import annotations

import json

from robobk.cli import main


def test_feeding_cycle_on_the_simulated_firmware(capsys, tmp_path):
    run_dir = tmp_path / "run"
    log = run_dir / "log.jsonl"
    rc = main(["run", "--port", "sim", "--bites", "1", "--json", "--out", str(run_dir)])
    cap = capsys.readouterr()
    assert cap.out, (rc, cap.err)             # rc 2: the run could not start; say why
    out = json.loads(cap.out)
    # progress as it goes: one line per state change on stderr, the log and the report kept
    places = [line.split("place ")[1].split()[0] for line in cap.err.splitlines()
              if line.startswith("t=")]
    assert places == out["trail"], cap.err
    assert "bites 1/1" in cap.err.splitlines()[-1]
    assert out["log"] == str(log) and out["html"] == str(run_dir / "summary.html")
    assert json.loads((run_dir / "summary.json").read_text())["trail"] == out["trail"]
    assert "Meal on sim" in (run_dir / "summary.html").read_text()
    records = [json.loads(line) for line in log.read_text().splitlines()]
    faults = [(round(r["t"], 2), r["name"], r["data"]) for r in records
              if r["kind"] == "plant" and not r["name"].startswith("move_")]
    assert out["trail"] == ["X0", "X1", "X2", "X3", "X4", "X5", "X6", "X7", "X0"], (
        out["trail"], out["plant"], faults)
    assert rc == 0 and out["ok"], out["why"]
    assert out["bites_delivered"] == 1
    # the face, the mouth and the food were found by the detectors on the twin's rendered frames
    assert out["vision"]["perception"] == "camera" and out["vision"]["frames"] > 0
    assert out["violations"] == []            # the twin's runtime safety checks held
    # the twin measured the peak near the face: under P12's 0.05 m/s, and above zero (the
    # spoon did come near the face, so the check could fail)
    assert 0.0 < out["peak_speed_near_face_mps"] <= 0.05
    assert out["rejected"] == 0
    assert out["link"]["reconnects"] == 0
    assert records[0]["kind"] == "start" and records[-1]["kind"] == "end"
    # the plant that ran was the firmware: its snapshot carries motor steps and homing
    assert records[-1]["plant"]["homed"] == 0x0F
    # the twin judged the run: its log alone gives the same safety verdict (replay --audit)
    assert main(["replay", str(log), "--audit", "--json"]) == 0
    audit = json.loads(capsys.readouterr().out)
    assert audit["same_as_run"] and audit["summary"]["violations"] == out["violations"] == []


def test_the_twin_person_presses_the_firmware_abort_pin(capsys, tmp_path):
    """The scripted person's e-stop drives A0: the firmware halts itself, the net goes to X8.
    (The camera is the first test's; here the twin's simulated sensor finds the face, so the
    run costs no rendering.)"""
    log = tmp_path / "run.jsonl"
    rc = main(["run", "--port", "sim", "--bites", "1", "--person", "estop", "--json", "--no-camera",
               "--log", str(log), "--out", str(tmp_path / "run"), "--quiet"])
    cap = capsys.readouterr()
    assert cap.out, (rc, cap.err)
    out = json.loads(cap.out)
    assert rc == 1 and not out["ok"]                 # the meal did not end in X0
    assert out["trail"][-2:] == ["X5", "X8"], out
    assert "0 of 1 bites delivered; ended in X8" in out["why"] and "estop_pressed" in out["why"]
    assert out["plant"]["alarm"] == "ESTOP_PIN" and out["plant"]["drives"] is False
    records = [json.loads(line) for line in log.read_text().splitlines()]
    presses = [r for r in records if r["kind"] == "plant" and r["name"] == "estop_pressed"]
    assert [p["data"] for p in presses] == [{"source": "pin"}]
    assert "t=" not in cap.err                          # --quiet: no progress lines
    assert (tmp_path / "run" / "summary.html").is_file() and not (tmp_path / "run" / "log.jsonl").exists()
