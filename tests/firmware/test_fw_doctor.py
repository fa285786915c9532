"""`robobk doctor --port sim`: the bring-up checks pass on a sound simulated arm, measure the
home positions the simulated switches imply, and write a hardware file that `robobk run`
reads; a fault the maker would meet (a cut limit wire) fails its check and writes nothing."""

from __future__ import annotations

import io
import json

from robobk.cli import main
from robobk.config.options import load_options
from robobk.config.poses import load_poses
from robobk.config.scenario import default_scenario
from robobk.hardware import Command, Config, Link
from robobk.hardware.doctor import SimMaker, TerminalMaker, run_doctor
from robobk.hardware.sim import SimFirmware
from robobk.kinematics import default_arm


def _home():
    return load_poses(scenario=default_scenario())["home"]


def test_doctor_on_the_simulated_arm_passes_and_writes_the_hardware_file(tmp_path, capsys):
    out = tmp_path / "hardware.yaml"
    rc = main(["doctor", "--port", "sim", "--json", "--write", str(out)])
    cap = capsys.readouterr()
    assert cap.out, (rc, cap.err)           # rc 2: it could not run; say why
    report = json.loads(cap.out)
    assert rc == 0, report
    names = [c["name"] for c in report["checks"]]
    for n in ("firmware", "protocol hash", "e-stop pressed", "e-stop released", "J1 limit switch",
              "J3 limit switch", "hold button", "resume button", "load cell tare",
              "load cell scale", "J4 steps per radian", "homing", "EEPROM saved"):
        assert n in names
    # the measured home positions are where the simulated switches open (one step past
    # where they close), in the home pose's motor steps
    expected = load_options(None, _home()).home_steps
    assert tuple(report["measured"]["home_steps"]) == tuple(expected)
    # and the file is a hardware file robobk run accepts, with those values
    opts = load_options(str(out))
    assert opts.home_steps == tuple(expected)
    assert opts.park_steps is not None


def test_a_cut_limit_wire_fails_its_check():
    home = _home()
    opts = load_options(None, home)
    with SimFirmware(clock="lockstep", limit_at=dict(enumerate(opts.sim_limit_at))) as sim, \
            Link(sim.port, timeout=0.3, heartbeat=None, sim_clock=sim.clock) as link:
        sim.cut_wire(2)
        report = run_doctor(link, SimMaker(sim, default_arm()), default_arm(), home, opts,
                            timeout=5.0)
    checks = {c["name"]: c for c in report.checks}
    assert not checks["J3 limit switch"]["ok"] and "never released" in checks["J3 limit switch"]["detail"]
    assert checks["J1 limit switch"]["ok"]
    assert not checks["motion"]["ok"] and "homing" not in checks   # nothing moved
    assert not report.ok and "hardware_file" not in report.measured


def test_the_terminal_maker_reads_scripted_answers():
    out = io.StringIO()
    m = TerminalMaker(io.StringIO("\nn\ny\n"), out)
    m.act("estop:press", "press the e-stop")
    assert m.confirm("did J1 turn?") is False
    assert m.confirm("did J2 turn?") is True
    assert "press the e-stop, then press Enter" in out.getvalue()



def _calibrate(sim, link, maker, mass_g=100.0):
    from robobk.hardware.doctor import DoctorReport
    from robobk.hardware.doctor_load import calibrate_load_cell

    report = DoctorReport()
    link.command(Command.STATUS)
    sim.clock.grant(0.05)                        # a few samples in
    ok = calibrate_load_cell(link, maker, report, mass_g, timeout=5.0)
    return ok, report, {c["name"]: c for c in report.checks}


def test_the_doctor_tares_and_scales_the_load_cell_and_the_eeprom_keeps_them():
    from robobk.hardware import Event
    from robobk.hardware.doctor import _wait_event

    # the simulated bridge reads 150000 counts empty and 180000 counts per N: neither is
    # the firmware's default (0, 213850), so both must be measured
    with SimFirmware(clock="lockstep") as sim, \
            Link(sim.port, timeout=0.3, heartbeat=None, sim_clock=sim.clock) as link:
        maker = SimMaker(sim, default_arm(), cell_offset=150000, cell_scale=180000)
        ok, report, checks = _calibrate(sim, link, maker)
        assert ok and checks["load cell tare"]["ok"] and checks["load cell scale"]["ok"], checks
        assert abs(report.measured["load_tare"] - 150000) <= 200           # a mN is 180 counts
        assert abs(report.measured["load_scale"] - 180000) <= 0.01 * 180000
        link.command(Command.SAVE_CONFIG)             # ~0.7 s of the firmware's time
        assert _wait_event(link, Event.CONFIG_SAVED, 20.0).fields["ok"] == 1
        sim.reset()
        sim.clock.grant(0.2)
        stored = [link.command(Command.GET_CONFIG, p, 0)["value"]
                  for p in (Config.LOAD_TARE, Config.LOAD_SCALE)]
        assert stored == [report.measured["load_tare"], report.measured["load_scale"]]


def test_a_dead_amplifier_fails_the_load_cell_check():
    with SimFirmware(clock="lockstep") as sim, \
            Link(sim.port, timeout=0.3, heartbeat=None, sim_clock=sim.clock) as link:
        sim.ctl("hx711_mode dead")
        ok, report, checks = _calibrate(sim, link, SimMaker(sim, default_arm()))
    assert not ok and not checks["load cell"]["ok"] and "no samples" in checks["load cell"]["detail"]
