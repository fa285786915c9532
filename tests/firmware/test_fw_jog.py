"""``robobk jog --port sim``: manual mode on the firmware in simavr, through the command line
(docs/build.md, "Manual mode"): a jog within the limits moves the arm, one beyond them is
refused with nothing moved, and a taught pose loads as a named pose."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.cli import main
from robobk.config.poses import load_poses


def test_jog_on_the_simulated_firmware_moves_within_the_limits_and_teaches(tmp_path, capsys):
    script = tmp_path / "jog.txt"
    script.write_text("J1 +5\nJ2 +30   # beyond J2's 144 deg\nwhere\nteach probe\nquit\nJ1 +5\n")
    teach = tmp_path / "poses.yaml"
    code = main(["jog", "--port", "sim", "--script", str(script), "--teach", str(teach)])
    out, err = capsys.readouterr()
    assert code == 0, err
    home = np.degrees(load_poses()["home"])
    assert "J1 +5 deg: at" in out
    assert "refused (line 2): J2 +30 deg: expected J2 within -144..144 deg" in out, out
    assert "nothing moved" in out and out.count("refused") == 1
    probe = np.degrees(load_poses(teach)["probe"])
    # the reported pose after the one move (the firmware's steps, so within a step's angle)
    assert probe == pytest.approx(home + [5, 0, 0, 0], abs=0.2), out
    assert out.count("J1 +5 deg: at") == 1           # nothing runs after quit
