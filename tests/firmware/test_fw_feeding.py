"""`robobk run --port sim` on the simulated firmware, Drake as the twin: the scripted person's
e-stop.  The whole feeding cycle at default settings is the first meal of docs/build.md's
walkthrough (tests/test_build_walkthrough.py, step "run"), run once in the suite.

At default settings: the firmware runs in lockstep with the plant, so every time limit is
simulated time and a loaded host only makes the meal take longer.  It is the end-to-end
proof that the supervisor, SerialPlant, the link, the protocol and the firmware work
together, and that the governed approach, run by the firmware's look-ahead planner, keeps
the spoon under P12's speed with the simulation's own governor.
"""

from __future__ import annotations

import json

from robobk.cli import main


def test_the_twin_person_presses_the_firmware_abort_pin(capsys, tmp_path):
    """The scripted person's e-stop drives A0: the firmware halts itself, the net goes to X8.
    (The camera is the walkthrough meal's; here the twin's simulated sensor finds the face, so the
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
