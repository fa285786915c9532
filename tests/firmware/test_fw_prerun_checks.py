"""`robobk run` runs every pre-run check of `robobk simulate` before it opens the port."""

from __future__ import annotations

import shutil

from robobk.cli import main
from robobk.config.paths import MODELS_DIR


def test_run_refuses_a_stand_off_inside_the_keep_out_sphere_before_any_frame(sim, tmp_path,
                                                                             capsys):
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    sc = models / "scenario.yaml"
    assert "stand_off_mm: 67.0" in sc.read_text()
    # the bowl's centre is outside P12's sphere at 40 mm, its far corner would be inside
    sc.write_text(sc.read_text().replace("stand_off_mm: 67.0", "stand_off_mm: 40.0"))

    rc_sim = main(["simulate", "--bites", "1", "--scenario", str(sc), "--no-camera",
                   "--out", str(tmp_path / "sim")])
    refused_sim = capsys.readouterr().err
    # the real firmware in simavr, behind its pty: the run is pointed at it
    rc_run = main(["run", "--port", sim.port, "--bites", "1", "--scenario", str(sc)])
    refused_run = capsys.readouterr().err

    assert rc_sim == 2 and "feeding.stand_off_mm" in refused_sim and "keep-out" in refused_sim
    # the same message, after each command's prefix ("robobk simulate: error: ")
    assert rc_run == 2 and refused_run.startswith("robobk run: error: ")
    assert refused_run.split(": error: ", 1)[1] == refused_sim.split(": error: ", 1)[1]
    status = sim.status()
    assert status.raw["rx"] == "0"              # not one byte reached the firmware: no enable,
    assert not status.enabled                   # no home, no move
    assert status.steps == (0, 0, 0, 0)[:len(status.steps)]
