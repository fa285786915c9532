"""SerialPlant on the firmware in simavr: the Plant protocol over the real link."""

from __future__ import annotations

import numpy as np
import pytest

from robobk.hardware import Event
from robobk.motion import angles_to_steps, trapezoid
from robobk.plants import Plant
from robobk.plants.serial import SerialPlant


def _until(plant, names, timeout=20.0):
    seen = []
    t0 = plant.now()
    while plant.now() - t0 < timeout:
        plant.advance(0.02)
        seen += plant.events()
        if any(e.name in names for e in seen):
            return seen
    raise AssertionError(f"none of {names} within {timeout} s: {seen}")


@pytest.fixture(scope="module")
def plant():
    p = SerialPlant("sim")
    yield p
    p.close()


def test_is_a_plant_and_homed(plant):
    assert isinstance(plant, Plant)
    st = plant.joint_state()
    assert st.drives_enabled and not st.moving
    assert plant.snapshot()["homed"] == 0x0F


def test_move_arrives_at_the_target_in_steps(plant):
    q0 = np.array(plant.joint_state().q)
    q1 = q0 + np.radians([4.0, -3.0, 5.0, 8.0])
    pulses0 = plant.sim.status().pos
    mid = plant.move(trapezoid(q0, q1, plant.arm), tag="t")
    ev = _until(plant, {"move_done"})
    done = [e for e in ev if e.name == "move_done"]
    assert done[0].data == {"move_id": mid, "tag": "t"}
    plant.advance(0.05)
    st = plant.snapshot()
    assert st["steps"] == [int(s) for s in angles_to_steps(q1, plant.arm)]
    # the simulated motors really turned by the commanded steps (J4 has no homing offset)
    moved = [int(a - b) for a, b in zip(angles_to_steps(q1, plant.arm), angles_to_steps(q0, plant.arm))]
    assert plant.sim.status().pos[3] - pulses0[3] == moved[3] != 0


def test_move_beyond_the_joint_limits_is_rejected(plant):
    q0 = np.array(plant.joint_state().q)
    q1 = q0.copy()
    q1[1] = plant.arm.upper[1] + 0.2
    traj = trapezoid(q0, q1, plant.arm)
    mid = plant.move(traj)
    ev = plant.events()
    assert [(e.name, e.data["reason"]) for e in ev if e.data.get("move_id") == mid] == [
        ("move_rejected", "joint limit")]


def test_a_move_through_a_joint_limit_between_its_ends_is_rejected(plant):
    """Every knot is checked, not only where the move starts and ends: a trajectory that
    leaves J2's range in its middle (at a knot the plant would not even send as a MOVE
    target) is refused before anything is sent, and nothing moves."""
    from robobk.motion import JointTrajectory

    q0 = np.array(plant.joint_state().q)
    q = np.repeat(q0[None], 21, axis=0)
    q[7, 1] = plant.arm.upper[1] + 0.05
    assert plant.arm.within_limits(q[[0, -1]]).all() and not plant.arm.within_limits(q).all()
    pos0 = plant.sim.status().pos
    mid = plant.move(JointTrajectory(np.linspace(0.0, 2.0, 21), q))
    ev = plant.events()
    assert [(e.name, e.data["reason"]) for e in ev if e.data.get("move_id") == mid] == [
        ("move_rejected", "joint limit")]
    plant.advance(0.1)
    assert plant.sim.status().pos == pos0 and not plant.joint_state().moving


def test_estop_then_enable_rehomes(plant):
    q0 = np.array(plant.joint_state().q)
    mid = plant.move(trapezoid(q0, q0 + np.radians([20, 0, 0, 0]), plant.arm))
    plant.advance(0.2)
    plant.estop()
    ev = plant.events()
    assert ("move_stopped", mid) in [(e.name, e.data.get("move_id")) for e in ev]
    assert not plant.drives_enabled
    assert not plant.sim.status().enabled
    mid2 = plant.move(trapezoid(q0, q0, plant.arm))
    assert [e.name for e in plant.events() if e.data.get("move_id") == mid2] == ["move_rejected"]
    plant.enable_drives()            # RESET_ALARM + HOME
    assert plant.drives_enabled and plant.snapshot()["homed"] == 0x0F


def test_abort_pin_is_estop_pressed(plant):
    plant.sim.press_abort(True)
    try:
        ev = _until(plant, {"estop_pressed"}, timeout=10)
        assert "estop_pressed" in [e.name for e in ev]
        assert not plant.drives_enabled
    finally:
        plant.sim.press_abort(False)
    ev = _until(plant, {"estop_released"}, timeout=10)     # seen in STATUS: the net's u9
    assert [e.data for e in ev if e.name == "estop_released"] == [{"source": "pin"}]
    plant.enable_drives()
    assert plant.drives_enabled


def test_an_estop_whose_event_was_lost_is_seen_in_status(plant, monkeypatch):
    """The ESTOP event can be lost with a corrupted frame: STATUS's e-stop flag says it too,
    once (and the event arriving late does not say it twice)."""
    held = []
    monkeypatch.setattr(plant, "_on_fw_event",
                        lambda ev: held.append(ev) if ev.kind == Event.ESTOP else None)
    plant.link._listeners[:] = [plant._on_fw_event]
    plant.sim.press_abort(True)
    try:
        ev = _until(plant, {"estop_pressed"}, timeout=10)
        assert [e.name for e in ev].count("estop_pressed") == 1
        assert held, "the firmware did send its ESTOP event (dropped here)"
        plant._pump_events(held)                    # the lost event turns up after all
        assert "estop_pressed" not in [e.name for e in plant.events()]
        assert not plant.drives_enabled
    finally:
        plant.sim.press_abort(False)
    _until(plant, {"estop_released"}, timeout=10)
    monkeypatch.undo()
    plant.link._listeners[:] = [plant._on_fw_event]
    plant.enable_drives()
    assert plant.drives_enabled


def test_the_load_cell_is_read_from_status_and_a_contact_is_the_firmwares_fault(plant):
    from robobk.hardware import Command, Config
    from robobk.hardware.sim_host import newtons_to_counts

    # the host sent its contact limit (safety.contact_limit_n, 4 N) to the firmware
    assert plant.link.command(Command.GET_CONFIG, Config.CONTACT_LIMIT, 0)["value"] == 4000
    plant.sim.ctl(f"hx711 {newtons_to_counts(0.098)}")        # 10 g on the spoon
    plant.advance(0.1)
    r = plant.load_reading()
    assert r.healthy and abs(r.grams - 10.0) < 0.2, r
    seq = r.seq
    plant.advance(0.1)
    assert plant.load_reading().seq != seq                     # fresh samples keep coming
    plant.sim.ctl(f"hx711 {newtons_to_counts(-6.0)}")          # the spoon pushed up, hard
    try:
        ev = _until(plant, {"fault"}, timeout=10)
        assert [e.data["code"] for e in ev if e.name == "fault"] == ["CONTACT"]
        assert not plant.drives_enabled and not plant.sim.status().enabled
    finally:
        plant.sim.ctl(f"hx711 {newtons_to_counts(0.0)}")
    plant.advance(0.05)
    plant.enable_drives()                                      # RESET_ALARM + HOME
    assert plant.drives_enabled


def test_a_fault_code_this_host_does_not_know_is_a_generic_fault(plant):
    from robobk.hardware.frames import EventMessage

    plant._pump_events([EventMessage(0, Event.FAULT, {"code": 153})])
    ev = [e for e in plant.events() if e.name == "fault"]
    assert [e.data["code"] for e in ev] == ["UNKNOWN_153"]


def test_hardware_options_file_loads_and_bad_files_name_the_line(tmp_path):
    from robobk.config.options import load_options
    from robobk.errors import DataFileError
    from robobk.hardware.sim import FIRMWARE_DIR

    opts = load_options(FIRMWARE_DIR / "hardware.example.yaml")
    assert opts.home_steps == (0, 0, 0, 0) and opts.park_steps is None
    bad = tmp_path / "hw.yaml"
    bad.write_text("home_on_start: true\nhoming_speed: [400, 400, 400]\n")
    with pytest.raises(DataFileError) as e:
        load_options(bad)
    assert "hw.yaml, line 2" in str(e.value) and "4 values" in str(e.value)
    bad.write_text("homing_sped: [1, 2, 3, 4]\n")
    with pytest.raises(DataFileError) as e:
        load_options(bad)
    assert "unknown key 'homing_sped'" in str(e.value)


def test_simulated_switches_sit_beyond_the_joint_limits():
    from robobk.config.options import load_options
    from robobk.kinematics import default_arm
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario

    arm = default_arm()
    home = load_poses(scenario=default_scenario())["home"]
    opts = load_options(None, home, arm)
    lower = angles_to_steps(arm.lower, arm)
    home_m = angles_to_steps(home, arm)
    for i in range(3):
        assert opts.home_steps[i] < lower[i]                 # never reached by a valid pose
        assert opts.sim_limit_at[i] == opts.home_steps[i] - 1 - home_m[i]
    assert opts.park_steps == tuple(int(x) for x in home_m)


@pytest.mark.parametrize("text, key", [
    ("park_steps: [99999999999, 0, 0, 0]\n", "park_steps.0"),          # was a traceback
    ("homing_pulloff: [40, 40, 40, 0]\nhoming_speed: [400, 99999, 400, 0]\n", "homing_speed.1"),
    ("home_steps: [0, 0, 0, 2000000]\n", "home_steps.3"),
    ("max_segments: 0\n", "max_segments"),
    ("max_segments: 9\n", "max_segments"),
    ("home_timeout_s: .nan\n", "home_timeout_s"),
    ("home_timeout_s: -1\n", "home_timeout_s"),
])
def test_hardware_options_out_of_range_name_the_key(tmp_path, text, key):
    """Values the firmware would refuse (or the link could not encode) fail at load, with
    the line and key, before any port is opened."""
    from robobk.config.options import load_options
    from robobk.errors import DataFileError

    bad = tmp_path / "hw.yaml"
    bad.write_text(text)
    with pytest.raises(DataFileError) as e:
        load_options(bad)
    line = text.count("\n", 0, text.index(key.split(".")[0])) + 1
    assert f"hw.yaml, line {line} ({key})" in str(e.value)


def test_serial_plant_refuses_bad_options_before_opening_the_port():
    from dataclasses import replace

    from robobk.errors import RobobkError
    from robobk.plants.serial import SerialPlant, SerialPlantOptions

    with pytest.raises(RobobkError, match="max_segments"):
        SerialPlant("/dev/nonexistent", options=replace(SerialPlantOptions(), max_segments=0))


def test_default_run_limit_stretches_with_the_timeout_scale():
    """--timeout-scale stretches the place timeouts for a slow host; the run's own wall
    limit must stretch with them, or a slow host ends a healthy meal as 'not finished'."""
    import argparse

    from robobk.commands.run import run_limit

    a = argparse.Namespace(max_time=None, bites=2, timeout_scale=3.0)
    assert run_limit(a) == 3.0 * run_limit(argparse.Namespace(max_time=None, bites=2,
                                                                timeout_scale=1.0))
    assert run_limit(argparse.Namespace(max_time=7.0, bites=2, timeout_scale=3.0)) == 7.0


def test_a_failed_start_leaves_no_simulator_and_no_drivers_on(monkeypatch):
    """Homing that fails inside the constructor: nobody holds the plant to close it, so the
    constructor must shut the link (drivers off) and the simulator down itself."""
    import robobk.hardware.sim as simmod
    from dataclasses import replace

    from robobk.errors import PlantFault
    from robobk.plants.serial import SerialPlantOptions

    started = []
    orig = simmod.SimFirmware.__init__

    def spy(self, *a, **k):
        orig(self, *a, **k)
        started.append(self)

    monkeypatch.setattr(simmod.SimFirmware, "__init__", spy)
    # switches far away and a short time limit: homing cannot finish
    opts = replace(SerialPlantOptions(), home_timeout_s=0.3, sim_limit_at=(-10**6,) * 3)
    with pytest.raises(PlantFault, match="homing"):
        SerialPlant("sim", options=opts)
    assert len(started) == 1
    assert started[0]._proc.poll() is not None        # the harness exited


def test_stop_ends_a_trajectory_of_several_firmware_moves(plant):
    """A trajectory that is not one trapezoid becomes several MOVEs; STOP drops the queued
    ones, so the last MOVE's MOVE_DONE never comes: the stop must still end the move."""
    from robobk.motion import through_poses

    q0 = np.array(plant.joint_state().q)
    qa = q0 + np.radians([10.0, 0.0, 0.0, 10.0])
    q1 = q0 + np.radians([20.0, 0.0, 0.0, 20.0])
    mid = plant.move(through_poses([q0, qa, q1], plant.arm), tag="multi")
    plant.advance(0.1)
    plant.stop()
    ev = _until(plant, {"move_stopped", "move_done"})
    ends = [e for e in ev if e.data.get("move_id") == mid]
    assert [(e.name, e.data.get("reason")) for e in ends] == [("move_stopped", "stop")]
    assert not plant.joint_state().moving


@pytest.mark.parametrize("port_sim", [False, True], ids=["real arm", "port sim"])
def test_a_park_pose_beyond_the_joint_limits_is_refused_on_every_path(tmp_path, port_sim):
    from robobk.config.options import load_options
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario
    from robobk.errors import DataFileError, RobobkError
    from robobk.kinematics import default_arm
    from robobk.plants.serial import SerialPlant, SerialPlantOptions

    import numpy as np

    arm = default_arm()
    home = load_poses(scenario=default_scenario())["home"] if port_sim else None
    hw = tmp_path / "hardware.yaml"
    beyond = angles_to_steps(np.radians([0.0, 0.0, 0.0, 0.0]), arm)
    beyond[1] = angles_to_steps(np.radians([0.0, 150.0, 0.0, 0.0]), arm)[1]   # J2 limit 144 deg
    hw.write_text(f"park_steps: {[int(x) for x in beyond]}\n")
    with pytest.raises(DataFileError) as e:
        load_options(hw, home, arm)
    assert "line 1 (park_steps.1)" in str(e.value) and "J2 at 150.0 deg" in str(e.value)
    assert "J2 -144..144 deg" in str(e.value)
    # inside the limits it is used as given, on the simulated arm as well
    inside = angles_to_steps(np.radians([10.0, 100.0, -100.0, 0.0]), arm)
    hw.write_text(f"park_steps: {[int(x) for x in inside]}\n")
    assert load_options(hw, home, arm).park_steps == tuple(int(x) for x in inside)
    # the plant itself refuses such options before it opens its port
    with pytest.raises(RobobkError, match="park_steps.1"):
        SerialPlant("/no/such/port", options=SerialPlantOptions(park_steps=tuple(int(x) for x in beyond)))


@pytest.mark.parametrize("key, value", [("home_steps", "[0, 0, 0, 0]"),
                                        ("homing_speed", "[100, 100, 100, 0]"),
                                        ("sim_limit_at", "[-10, -10, -10]")])
def test_port_sim_refuses_rather_than_replaces_the_switch_keys_of_a_hardware_file(tmp_path, key, value):
    from robobk.config.options import load_options
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario
    from robobk.errors import DataFileError

    hw = tmp_path / "hardware.yaml"
    hw.write_text(f"home_timeout_s: 20.0\n{key}: {value}\n")
    assert load_options(hw).home_timeout_s == 20.0                     # the real arm: used
    with pytest.raises(DataFileError) as e:
        load_options(hw, load_poses(scenario=default_scenario())["home"])
    assert f"line 2 ({key})" in str(e.value) and "with --port sim" in str(e.value)
    # the simulated arm's own values (a file robobk doctor --port sim wrote) are accepted
    home = load_poses(scenario=default_scenario())["home"]
    own = load_options(None, home)
    hw.write_text(f"{key}: {list(getattr(own, key))}\n")
    assert getattr(load_options(hw, home), key) == getattr(own, key)
