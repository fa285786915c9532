"""E-stop pin, ESTOP command, host watchdog and reset, through the real firmware."""

from __future__ import annotations

import time

from robobk.hardware import Alarm, Command, Error, Event, State
from robobk.hardware.protocol_gen import WATCHDOG_MS
from robobk.hardware.sim import F_CPU

from .fil_helpers import sim_link, sim_wait

US = F_CPU // 1_000_000   # cycles per microsecond


def _moving(sim, link, steps=3000):
    link.command(Command.MOVE, steps, steps, steps, steps, 0)
    t0 = sim.status().steps
    deadline = time.monotonic() + 20.0      # generous: the simulator may be starved
    while time.monotonic() < deadline:
        time.sleep(0.005)
        if sim.status().steps[0] > t0[0] + 20:
            return
    raise AssertionError("the move did not start")


def _stopped(sim, wait=0.05):
    """No pulse over ``wait`` s of *simulated* time (a wall-clock sleep may cover none)."""
    a = sim.status()
    b = sim_wait(sim, wait)
    assert b.steps == a.steps, "steps continued"
    return b


def test_abort_pin_stops_pulses_and_disables_drivers(sim, ready):
    link = ready
    _moving(sim, link)
    cycle = sim.press_abort(True)
    ev = link.wait_event(Event.ESTOP, timeout=10)
    assert ev.fields["source"] == Alarm.ESTOP_PIN
    s = _stopped(sim)
    assert not s.enabled
    assert s.last_step - cycle <= 100 * US       # abort pin to last pulse <= 100 us
    st = link.command(Command.STATUS)
    assert st["state"] == State.ALARM and st["alarm"] == Alarm.ESTOP_PIN and st["homed"] == 0
    # the alarm cannot be cleared while the button is held
    assert link.command(Command.RESET_ALARM, check=False)["error"] == Error.ALARM
    sim.press_abort(False)
    link.command(Command.RESET_ALARM)
    assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


def test_estop_command_stops_pulses_within_2ms(sim, ready):
    link = ready
    _moving(sim, link)
    link.command(Command.ESTOP)
    s = _stopped(sim)
    assert not s.enabled
    # rx_last: the cycle the last byte of the last frame (our ESTOP) reached the MCU
    assert s.last_step - int(s.raw["rx_last"]) <= 2000 * US
    assert link.wait_event(Event.ESTOP, timeout=10).fields["source"] == Alarm.ESTOP_CMD


def test_watchdog_fires_when_the_host_goes_silent(sim, ready):
    link = ready
    _moving(sim, link, steps=8000)
    link.stop_heartbeat()
    ev = link.wait_event(Event.WATCHDOG, timeout=10)
    assert ev.kind == Event.WATCHDOG
    s = _stopped(sim)
    assert not s.enabled
    silent_ms = (s.last_step - int(s.raw["rx_last"])) / (F_CPU / 1000)
    assert WATCHDOG_MS - 1 <= silent_ms <= WATCHDOG_MS + 10
    link.start_heartbeat()
    st = link.command(Command.STATUS)
    assert st["alarm"] == Alarm.WATCHDOG and st["homed"] == 0


def test_garbage_and_half_frames_do_not_feed_the_watchdog(sim, ready):
    """Only a whole valid frame feeds the watchdog: a babbling line (random bytes, frames
    cut short, frames with a bad CRC) while the host is otherwise silent still stops it."""
    import random

    from robobk.hardware.frames import encode_command, encode_frame

    link = ready
    _moving(sim, link, steps=8000)
    link.stop_heartbeat()
    t0 = sim.status()
    rng = random.Random(3)
    ping = encode_frame(9, encode_command(Command.PING))
    bad_crc = ping[:-2] + bytes([ping[-2] ^ 0x55]) + ping[-1:]
    ev = None
    while ev is None:
        junk = bytes(b for b in rng.randbytes(24) if b != 0)   # no delimiter: nothing completes
        for chunk in (junk, ping[:3], bad_crc, ping[:-2] + b"\x00"):
            link.send_raw(chunk)
        events = [e for e in link.drain_events() if e.kind == Event.WATCHDOG]
        ev = events[0] if events else None
        st = sim_wait(sim, 0.02)
        assert st.cycle - t0.cycle < 5 * WATCHDOG_MS * F_CPU // 1000, "the watchdog never fired"
    s = _stopped(sim)
    assert not s.enabled
    link.start_heartbeat()
    assert link.command(Command.STATUS)["alarm"] == Alarm.WATCHDOG


def test_heartbeat_keeps_the_watchdog_fed(sim, ready):
    link = ready
    sim_wait(sim, 1.0)   # four watchdog periods (simulated) with only heartbeats on the wire
    assert sim.status().enabled
    st = link.command(Command.STATUS)
    assert st["alarm"] == Alarm.NONE and st["homed"] == 0x0F
    assert not [e for e in link.drain_events() if e.kind == Event.WATCHDOG]


def test_idle_disabled_firmware_has_no_watchdog_alarm(sim):
    sim_wait(sim, 0.4)   # nobody connected, drivers off: nothing to stop, no alarm
    with sim_link(sim) as link:
        assert link.command(Command.STATUS)["alarm"] == Alarm.NONE


def test_reset_leaves_position_unknown_until_homed(sim, ready):
    from .fil_helpers import configure_fast, home_all

    link = ready
    link.command(Command.MOVE, 200, 200, 200, 200, 0)
    link.wait_event(Event.MOVE_DONE, timeout=10)
    assert link.command(Command.STATUS)["homed"] == 0x0F
    sim.reset()
    boot = link.wait_event(Event.BOOT, timeout=10)
    assert boot.kind == Event.BOOT
    st = link.command(Command.STATUS)
    assert st["homed"] == 0 and st["state"] == State.DISABLED
    assert not sim.status().enabled
    link.command(Command.ENABLE)
    assert link.command(Command.MOVE, 10, 10, 10, 10, 0, check=False)["error"] == Error.NOT_HOMED
    configure_fast(link)
    home_all(link)
    assert link.command(Command.STATUS)["homed"] == 0x0F


def test_disable_leaves_position_unknown_until_homed(sim, ready):
    """Unpowered, a joint can be turned by hand or by gravity: after DISABLE no MOVE is
    accepted until the joints are homed again (safety case H4)."""
    from .fil_helpers import configure_fast, home_all

    link = ready
    link.command(Command.MOVE, 200, 200, 200, 200, 0)
    link.wait_event(Event.MOVE_DONE, timeout=10)
    assert link.command(Command.STATUS)["homed"] == 0x0F
    link.command(Command.DISABLE)
    st = link.command(Command.STATUS)
    assert st["homed"] == 0 and st["state"] == State.DISABLED and not sim.status().enabled
    link.command(Command.ENABLE)
    assert link.command(Command.MOVE, 10, 10, 10, 10, 0, check=False)["error"] == Error.NOT_HOMED
    configure_fast(link)
    home_all(link)
    assert link.command(Command.STATUS)["homed"] == 0x0F


def test_abort_press_is_reported_even_during_another_alarm(sim, ready):
    link = ready
    link.command(Command.ESTOP)
    assert link.wait_event(Event.ESTOP, timeout=10).fields["source"] == Alarm.ESTOP_CMD
    sim.press_abort(True)
    assert link.wait_event(Event.ESTOP, timeout=10).fields["source"] == Alarm.ESTOP_PIN
    assert link.command(Command.STATUS)["alarm"] == Alarm.ESTOP_CMD   # the first cause stays
    sim.press_abort(False)
