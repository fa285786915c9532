"""Fail-safe inputs and the stored configuration, through the real firmware in simavr:
cut wires of the NC e-stop and limit inputs, the motor-power contactor's feedback, debounced
limits, the EEPROM configuration (corrupt, foreign, saved and reloaded), the hold and resume
buttons, and the switch positions HOMED reports."""

from __future__ import annotations

import struct

import pytest

from robobk.hardware import Alarm, Command, Config, Error, Event, Flag, State
from robobk.hardware.frames import crc16
from robobk.hardware.protocol_gen import (CONFIG_DEFAULT, CONTACTOR_SETTLE_MS, EEPROM_LAYOUT,
                                          EEPROM_MAGIC, ConfigState)
from robobk.hardware.sim import SimFirmware

from .fil_helpers import LIMIT_AT, configure_fast, home_all, sim_link, sim_wait

N_PARAMS = max(int(c) for c in Config)


def image(values=None, magic=EEPROM_MAGIC, layout=EEPROM_LAYOUT):
    """An EEPROM image as the firmware writes it (config.h), from {Config: 4 values}."""
    vals = dict(CONFIG_DEFAULT)
    vals.update(values or {})
    body = struct.pack("<HBB", magic, layout, N_PARAMS * 4)
    for p in range(1, N_PARAMS + 1):
        body += struct.pack("<4i", *vals[Config(p)])
    c = crc16(body)
    return body + bytes([c >> 8, c & 0xFF])


def _latched(link, alarm, resettable=False):
    """The alarm is latched: ENABLE refused, and RESET_ALARM too unless ``resettable`` (a
    limit: resetting unhomes every joint, and homing then meets the cut wire)."""
    st = link.command(Command.STATUS)
    assert st["state"] == State.ALARM and st["alarm"] == alarm, st
    assert link.command(Command.ENABLE, check=False)["error"] == Error.ALARM
    if not resettable:
        assert link.command(Command.RESET_ALARM, check=False)["error"] == Error.ALARM
    return st


def test_a_cut_estop_wire_is_a_latched_alarm(sim, ready):
    link = ready
    sim.cut_wire("estop")
    assert link.wait_event(Event.ESTOP, timeout=10).fields["source"] == Alarm.ESTOP_PIN
    st = _latched(link, Alarm.ESTOP_PIN)
    assert st["flags"] & Flag.ESTOP_PIN and st["homed"] == 0
    assert not sim.status().enabled
    sim_wait(sim, 0.1)   # the contactor dropped the motor power with the circuit
    assert not link.command(Command.STATUS)["flags"] & Flag.POWER
    sim.cut_wire("estop", False)   # mended: the latch clears only on request
    sim_wait(sim, 0.05)
    assert link.command(Command.STATUS)["alarm"] == Alarm.ESTOP_PIN
    link.command(Command.RESET_ALARM)
    assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


def test_a_cut_limit_wire_on_a_homed_axis_is_a_latched_alarm_even_at_rest(sim, ready):
    link = ready
    assert link.command(Command.STATUS)["state"] == State.IDLE
    sim.cut_wire(1)
    ev = link.wait_event(Event.LIMIT_HIT, timeout=10)
    assert ev.fields["mask"] & 0b010
    st = _latched(link, Alarm.LIMIT, resettable=True)
    assert st["flags"] & Flag.LIMIT_Y and st["homed"] == 0
    sim_wait(sim, 0.05)
    assert link.command(Command.STATUS)["alarm"] == Alarm.LIMIT   # it stays latched
    # homing with the wire still cut cannot find the switch opening: a latched failure
    link.command(Command.RESET_ALARM)
    link.command(Command.ENABLE)
    link.command(Command.SET_CONFIG, Config.MAX_TRAVEL, 1, 300)
    link.command(Command.HOME, 0x0F)
    assert link.wait_event(Event.FAULT, timeout=10).fields["code"] == Alarm.HOMING_FAILED
    _latched(link, Alarm.HOMING_FAILED, resettable=True)


def test_a_limit_glitch_shorter_than_the_debounce_is_ignored(sim, ready):
    link = ready
    sim.cut_wire(0)
    sim.cut_wire(0, False)   # the two commands are microseconds apart in simulated time
    sim_wait(sim, 0.05)
    st = link.command(Command.STATUS)
    assert st["alarm"] == Alarm.NONE and st["homed"] == 0x0F


def test_a_welded_contactor_is_a_latched_alarm(sim, ready):
    link = ready
    sim.contactor("weld")
    sim.press_abort(True)
    assert link.wait_event(Event.ESTOP, timeout=10).fields["source"] == Alarm.ESTOP_PIN
    # power stays on with the circuit open: after the settle time a CONTACTOR fault
    ev = link.wait_event(Event.FAULT, timeout=10)
    assert ev.fields["code"] == Alarm.CONTACTOR
    sim.press_abort(False)
    sim_wait(sim, CONTACTOR_SETTLE_MS * 2e-3)
    sim.press_abort(True)     # the weld shows again on the next press
    sim_wait(sim, CONTACTOR_SETTLE_MS * 2e-3)
    assert link.command(Command.RESET_ALARM, check=False)["error"] == Error.ALARM


def test_a_contactor_that_drops_out_is_a_latched_alarm(sim, ready):
    link = ready
    sim.contactor("drop")
    assert link.wait_event(Event.FAULT, timeout=10).fields["code"] == Alarm.CONTACTOR
    _latched(link, Alarm.CONTACTOR)
    assert not sim.status().enabled
    sim.contactor("auto")
    sim_wait(sim, CONTACTOR_SETTLE_MS * 2e-3)
    link.command(Command.RESET_ALARM)
    assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


@pytest.mark.parametrize("how,state", [
    ("crc", ConfigState.CORRUPT), ("range", ConfigState.CORRUPT),
    ("magic", ConfigState.FOREIGN), ("layout", ConfigState.FOREIGN)])
def test_a_corrupt_or_foreign_eeprom_is_refused_and_latched(how, state):
    img = bytearray(image({Config.MAX_SPEED: (1234, 800, 800, 380)}))
    if how == "crc":
        img[10] ^= 0x01
    elif how == "range":
        img = bytearray(image({Config.MAX_SPEED: (999999, 800, 800, 380)}))
    elif how == "magic":
        img = bytearray(b"GRBL" + bytes(img[4:]))
    else:
        img = bytearray(image(layout=EEPROM_LAYOUT + 1))
    with SimFirmware(limit_at=LIMIT_AT, eeprom=bytes(img)) as sim, sim_link(sim, timeout=0.3) as link:
        # opening a port flushes what the firmware sent before: reset it, as a real Uno's
        # DTR does when the port opens, to hear its BOOT
        sim.reset()
        boot = link.wait_event(Event.BOOT, timeout=10)
        assert boot.fields["config"] == state
        assert link.wait_event(Event.FAULT, timeout=10).fields["code"] == Alarm.CONFIG
        _latched(link, Alarm.CONFIG)
        # refused, never used: the defaults are in RAM
        got = link.command(Command.GET_CONFIG, Config.MAX_SPEED, 0)["value"]
        assert got == CONFIG_DEFAULT[Config.MAX_SPEED][0]
        # repaired by saving a valid configuration
        link.command(Command.SAVE_CONFIG)
        assert link.wait_event(Event.CONFIG_SAVED, timeout=20).fields["ok"] == 1
        link.command(Command.RESET_ALARM)
        assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


def test_a_saved_configuration_is_used_after_a_reset(sim):
    with sim_link(sim, timeout=0.3) as link:
        sim.reset()   # see above: the BOOT after the port was opened
        assert link.wait_event(Event.BOOT, timeout=10).fields["config"] == ConfigState.BLANK
        link.command(Command.SET_CONFIG, Config.HOME_POSITION, 2, -4321)
        link.command(Command.SAVE_CONFIG)
        assert link.wait_event(Event.CONFIG_SAVED, timeout=20).fields["ok"] == 1
        stored = sim.eeprom_read(0, len(image()))
        assert stored == image({Config.HOME_POSITION: (0, 0, -4321, 0)})
        sim.reset()
        boot = link.wait_event(Event.BOOT, timeout=10)
        assert boot.fields["config"] == ConfigState.VALID
        assert link.command(Command.GET_CONFIG, Config.HOME_POSITION, 2)["value"] == -4321
        assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


def test_hold_and_resume_buttons_are_events(sim, link):
    link.drain_events()
    sim.press_button("hold")
    assert link.wait_event(Event.HOLD, timeout=10).kind == Event.HOLD
    assert link.command(Command.STATUS)["flags"] & Flag.HOLD
    sim.press_button("hold", False)
    sim.press_button("resume")
    assert link.wait_event(Event.RESUME, timeout=10).kind == Event.RESUME
    sim.press_button("resume", False)
    sim_wait(sim, 0.05)
    assert not [e for e in link.drain_events() if e.kind in (Event.HOLD, Event.RESUME)]


def test_homed_reports_where_each_switch_opened(sim, link):
    configure_fast(link)
    link.command(Command.MOVE, 0, 0, 0, 0, 0, check=False)
    ev = home_all(link)
    # power-up position 0; a switch opens one step above its --limit-at position
    assert [ev.fields[f"pos{i}"] for i in range(3)] == [LIMIT_AT[i] + 1 for i in range(3)]
