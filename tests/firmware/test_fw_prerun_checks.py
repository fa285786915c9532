"""`robobk run` runs every pre-run check of `robobk simulate` before it opens the port."""

from __future__ import annotations

import shutil

import pytest

from robobk.cli import main
from tests.measured import measured_hardware_file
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


# --- every file and option is checked before the port is opened -------------------------
# ``recorder://`` (tests/firmware/protocol_recorder.py) is a pyserial URL that records whether
# it was opened and what was written to it: a check that moved after opening fails here.

PARK_BEYOND = "park_steps: [4000, 3000, 600, 0]\n"         # J1 300 deg, J2 270 deg


def _recorder(monkeypatch):
    import serial

    from tests.firmware import protocol_recorder

    monkeypatch.setattr(serial, "protocol_handler_packages",
                        [*serial.protocol_handler_packages, "tests.firmware"])
    protocol_recorder.reset()
    return protocol_recorder


def _camera_with_nan_mount(tmp_path):
    p = tmp_path / "camera.yaml"
    text = (MODELS_DIR / "camera.yaml").read_text()
    assert "translation: [-0.00441," in text
    p.write_text(text.replace("translation: [-0.00441,", "translation: [.nan,"))
    return p


RUN_CASES = {
    "supervisor maps the e-stop to nothing": (
        lambda d: ["--config", _write(d, "supervisor.yaml", (MODELS_DIR / "supervisor.yaml")
                                      .read_text().replace("estop_pressed: u8", "estop_pressed: u99"))],
        ["event_signals.estop_pressed"]),
    "a place bound to an unknown action": (
        lambda d: ["--config", _write(d, "supervisor.yaml", (MODELS_DIR / "supervisor.yaml")
                                      .read_text().replace("  check_invariants: true",
                                                           "  check_invariants: true\n"
                                                           "  bindings: {X5: no_such_action}"))],
        ["supervisor.bindings.X5", "found 'no_such_action'"]),
    "park beyond the joint limits": (
        lambda d: ["--hardware", _write(d, "hardware.yaml", PARK_BEYOND)],
        ["hardware.yaml, line 1 (park_steps.0)", "J1 -180..180 deg", "J1 at 300.0 deg (4000 steps)"]),
    "no homing": (lambda d: ["--hardware", _write(d, "hardware.yaml", "home_on_start: false\n")],
                  ["(home_on_start)", "expected true", "found false"]),
    "NaN camera mount": (lambda d: ["--camera-file", str(_camera_with_nan_mount(d)),
                                    "--hardware", _measured(d)],
                         ["camera.yaml", "(key 'mount')", "finite numbers"]),
    # a real arm homes to what doctor measured, never to defaults (docs/build.md, "Bring-up")
    "no hardware file on a real port": (
        lambda d: [], ["--hardware: expected the hardware file robobk doctor --port PORT wrote",
                       "found none"]),
    "a hardware file without the measured home positions": (
        lambda d: ["--hardware", _write(d, "hardware.yaml", "park_steps: [0, 0, 0, 0]\n")],
        ["hardware.yaml: expected home_steps (measured by robobk doctor", "found none"]),
    "results already in --out": (
        lambda d: ["--out", _with_results(d), "--hardware", _measured(d)],
        ["expected a directory without a run's results", "summary.json"]),
    "unwritable log": (lambda d: ["--log", "/proc/1/robobk-run.log"],
                       ["--log /proc/1/robobk-run.log: expected a writable place"]),
}


def _with_results(d):
    """A directory holding an earlier run's summary (and no log)."""
    (d / "old").mkdir()
    (d / "old" / "summary.json").write_text("{}")
    return str(d / "old")


def _measured(d):
    from tests.measured import measured_hardware_file

    return measured_hardware_file(d)


def _write(d, name, text):
    p = d / name
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("case", sorted(RUN_CASES))
def test_run_checks_every_file_before_the_port_is_opened(tmp_path, capsys, monkeypatch, case):
    rec = _recorder(monkeypatch)
    argv, fragments = RUN_CASES[case]
    code = main(["run", "--port", "recorder://arm", "--bites", "1", "--no-twin", *argv(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("robobk run: error: ") and "Traceback" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert rec.OPENED == [] and bytes(rec.WRITTEN) == b""      # never opened, not one byte


def test_run_binds_the_supervisor_before_the_port_is_opened(tmp_path, capsys, monkeypatch):
    """What only the supervisor checks (a place whose action has no implementation in the
    code's action table; the files are all valid) fails before the port: robobk run binds
    the supervisor once on the ideal plant first."""
    from robobk.feeding import actions as feeding

    rec = _recorder(monkeypatch)
    real = feeding.feeding_actions

    def without_the_approach(meal):
        table = dict(real(meal))
        del table["approach_mouth"]
        return table

    monkeypatch.setattr(feeding, "feeding_actions", without_the_approach)
    code = main(["run", "--port", "recorder://arm", "--bites", "1", "--no-twin",
                 "--hardware", measured_hardware_file(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "binds to action 'approach_mouth'" in err, err
    assert rec.OPENED == [] and bytes(rec.WRITTEN) == b""


DOCTOR_CASES = {
    "park beyond the joint limits": (
        lambda d: ["--hardware", _write(d, "hardware.yaml", PARK_BEYOND)], ["(park_steps.0)"]),
    "no homing": (lambda d: ["--hardware", _write(d, "hardware.yaml", "home_on_start: false\n")],
                  ["(home_on_start)"]),
    "unwritable hardware file": (lambda d: ["--write", "/proc/1/hardware.yaml"],
                                 ["--write /proc/1/hardware.yaml: expected a writable place"]),
    "answers from a device": (lambda d: ["--answers", "/dev/zero"],
                              ["/dev/zero", "an answers file (a regular file)", "a character device"]),
    "answers too long": (lambda d: ["--answers", _write(d, "answers.txt", "\n" * 70000)],
                         ["answers.txt", "of at most 65536 bytes", "70000 bytes"]),
}


@pytest.mark.parametrize("case", sorted(DOCTOR_CASES))
def test_doctor_checks_every_file_before_the_port_is_opened(tmp_path, capsys, monkeypatch, case):
    rec = _recorder(monkeypatch)
    argv, fragments = DOCTOR_CASES[case]
    args = argv(tmp_path)
    if "--write" not in args:
        args += ["--write", str(tmp_path / "hw-out.yaml")]
    code = main(["doctor", "--port", "recorder://arm", *args])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("robobk doctor: error: ") and "Traceback" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert rec.OPENED == [] and bytes(rec.WRITTEN) == b""
    assert not (tmp_path / "hw-out.yaml").exists()


def test_each_run_gets_a_directory_of_its_own(tmp_path, monkeypatch):
    """Two runs in the same second never share (or overwrite) a results directory."""
    import argparse
    import time

    from robobk.commands.run import _out_dir

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(time, "strftime", lambda fmt, *a: fmt.replace("%Y%m%d-%H%M%S", "20260101-120000"))
    args = argparse.Namespace(out=None, log=None)
    first, log1 = _out_dir(args)
    assert first == tmp_path.joinpath("runs", "run-20260101-120000").relative_to(tmp_path)
    first.mkdir(parents=True)
    second, log2 = _out_dir(args)
    assert second.name == "run-20260101-120000-2" and log2 == second / "log.jsonl"


CAPTURE_CASES = {
    "no camera on a real port": (lambda d: ["--hardware", _measured(d)],
                                 ["--camera: expected the arm camera on a real port"]),
    "no hardware file": (lambda d: ["--camera", "0"], ["--hardware: expected the hardware file"]),
    "a views file already there": (lambda d: ["--camera", "0", "--out", _with_views(d)],
                                   ["expected a directory without a views file"]),
    "too few views": (lambda d: ["--camera", "0", "--views", "2"], ["--views"]),
}


def _with_views(d):
    (d / "old").mkdir()
    (d / "old" / "views.yaml").write_text("[]\n")
    return str(d / "old")


@pytest.mark.parametrize("case", sorted(CAPTURE_CASES))
def test_capture_checks_its_inputs_before_the_port_is_opened(tmp_path, capsys, monkeypatch, case):
    rec = _recorder(monkeypatch)
    argv, fragments = CAPTURE_CASES[case]
    args = argv(tmp_path)
    if "--out" not in args:
        args += ["--out", str(tmp_path / "views")]
    code = main(["calibrate", "capture", "--port", "recorder://arm", *args])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    for f in fragments:
        assert f in err, (f, err)
    assert rec.OPENED == [] and bytes(rec.WRITTEN) == b""
    assert not (tmp_path / "views" / "views.yaml").exists()
