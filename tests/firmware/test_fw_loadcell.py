"""The spoon's load cell in the firmware-in-the-loop harness: the HX711 emulated on A3/A4.

A force beyond CONTACT_LIMIT stops the steps and turns the drivers off within one HX711
period plus 3 ms of its onset, during the ramp up, the cruise and the ramp down of a move
(the onsets fall at different points of the 12.5 ms sample period); a dead or stuck
amplifier latches LOADCELL and never reads as a silent zero; reading the chip never holds
PD_SCK high long enough to power it down, and delays the step interrupt by a few cycles."""

from __future__ import annotations

from robobk.hardware import Alarm, Command, Config, Error, Event
from robobk.hardware.frames import Nak
from robobk.hardware.protocol_gen import CONFIG_DEFAULT, F_CPU, LOADCELL_HZ, LOADCELL_TIMEOUT_MS
from robobk.hardware.sim import SimFirmware
from robobk.hardware.sim_host import MS, SteppedHost, contact_halt_sweep, newtons_to_counts

from .fil_helpers import LIMIT_AT

PERIOD_MS = 1000 / LOADCELL_HZ                     # 12.5 ms
BOUND_MS = PERIOD_MS + 3.0
LIMIT_N = CONFIG_DEFAULT[Config.CONTACT_LIMIT][0] / 1000


def test_contact_beyond_the_limit_stops_every_phase_of_a_move_within_a_sample_period():
    # 800 steps at 4000 steps/s, 80000 steps/s^2: ramps of 50 ms around a 150 ms cruise; the
    # force comes just after a sample (it waits a whole period: the worst case) or mid-period
    phases = [(22, 0.02), (110, 0.5), (120, 0.02), (212, 0.02)]
    with SimFirmware(clock="manual", limit_at=LIMIT_AT) as sim:
        presses = contact_halt_sweep(sim, phases, LIMIT_N * 1.25, accel=80000, steps=800)
    for p in presses:
        assert p["moving"], p                               # the force came during the move
        assert p["alarm"] == Alarm.CONTACT and p["drives_off"], p
        assert p["pulses_after"] == 0, p
        assert 0 < p["drives_off_ms"] <= BOUND_MS, p
        assert p["last_pulse_ms"] <= BOUND_MS, p


def _host(sim, settle_ms=30):
    host = SteppedHost(sim)
    host.run(settle_ms * MS)                             # a few samples in
    return host


def _status(host):
    return host.command(Command.STATUS).fields


def test_a_load_below_the_limit_is_reported_and_a_contact_beyond_it_latches():
    with SimFirmware(clock="manual") as sim:
        host = _host(sim)
        assert host.command(Command.ENABLE).command == Command.ENABLE
        sim.ctl(f"hx711 {newtons_to_counts(0.147)}")       # 15 g of food
        host.run(30 * MS)
        st = _status(host)
        assert st["alarm"] == 0 and abs(st["load_mn"] - 147) <= 1, st
        sim.ctl(f"hx711 {newtons_to_counts(-LIMIT_N * 0.9)}")   # the lips pressing up, lightly
        host.run(30 * MS)
        st = _status(host)
        assert st["alarm"] == 0 and st["load_mn"] < -0.85 * LIMIT_N * 1000, st
        assert sim.status().enabled
        sim.ctl(f"hx711 {newtons_to_counts(-LIMIT_N * 1.1)}")   # a push beyond the limit
        host.run(int(BOUND_MS * MS))
        st = _status(host)
        assert st["alarm"] == Alarm.CONTACT and not sim.status().enabled, st
        reply = host.command(Command.RESET_ALARM)          # refused while the force lasts
        assert isinstance(reply, Nak) and reply.error == Error.ALARM, reply
        sim.ctl(f"hx711 {newtons_to_counts(0.0)}")
        host.run(30 * MS)
        assert host.command(Command.RESET_ALARM).command == Command.RESET_ALARM
        assert _status(host)["alarm"] == 0
        host.close()


def _dead_amplifier_latches(mode):
    with SimFirmware(clock="manual") as sim:
        host = _host(sim, settle_ms=450)                 # past the amplifier's start-up
        assert host.command(Command.ENABLE).command == Command.ENABLE
        seq0 = _status(host)["load_seq"]
        host.run(30 * MS)
        assert _status(host)["load_seq"] != seq0            # samples arrive while it lives
        onset = int(sim.ctl(f"hx711_mode {mode}")["cycle"])
        fault = host.wait_event(Event.FAULT, within_ms=LOADCELL_TIMEOUT_MS + 2 * PERIOD_MS)
        assert fault.fields["code"] == Alarm.LOADCELL
        st = _status(host)
        assert st["alarm"] == Alarm.LOADCELL and st["load_mn"] == 0, st
        assert not sim.status().enabled
        assert (int(sim.status().raw["en_change"]) - onset) / MS <= LOADCELL_TIMEOUT_MS + 2 * PERIOD_MS
        frozen = st["load_seq"]
        host.run(50 * MS)
        assert _status(host)["load_seq"] == frozen          # no made-up samples
        reply = host.command(Command.RESET_ALARM)
        assert isinstance(reply, Nak) and reply.error == Error.ALARM, reply
        sim.ctl("hx711_mode ok")
        host.run(100 * MS)                                  # the chip converts again
        assert host.command(Command.RESET_ALARM).command == Command.RESET_ALARM
        assert _status(host)["alarm"] == 0
        host.close()


def test_an_unplugged_amplifier_latches_loadcell_and_reads_no_silent_zero():
    _dead_amplifier_latches("dead")


def test_a_dout_stuck_low_latches_loadcell():
    _dead_amplifier_latches("stuck")


def test_reading_never_powers_the_chip_down_and_barely_delays_the_step_interrupt():
    with SimFirmware(clock="manual", limit_at=LIMIT_AT) as sim:
        host = SteppedHost(sim)
        for ax in range(4):
            host.command(Command.SET_CONFIG, Config.MAX_SPEED, ax, 20000)
            host.command(Command.SET_CONFIG, Config.ACCEL, ax, 200000)
        for ax in range(3):
            host.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, 5000)
        host.command(Command.ENABLE)
        host.command(Command.HOME, 0x0F)
        host.wait_event(Event.HOMED)
        pos = host.command(Command.STATUS).fields
        host.command(Command.MOVE, *(pos[f"pos{i}"] + 40000 for i in range(4)), 0)
        host.run(20 * MS)
        sim.ctl("stats_reset")
        reads0 = int(sim.status().raw["hx_reads"])
        host.run(120 * MS)                                   # cruising at 20 kHz on 4 axes
        st = sim.status().raw
        host.close()
    assert int(st["hx_reads"]) - reads0 >= 8, st            # ~9 samples in 120 ms
    assert int(st["hx_pd"]) == 0 and int(st["hx_bad"]) == 0, st
    assert int(st["hx_sck_max"]) <= 2 * F_CPU // 1_000_000, st   # <= 2 us; 60 us powers it down
    # a PD_SCK pulse masks interrupts for ~9 cycles; with the 1 kHz tick's interrupt (higher
    # priority) in front, the step interrupt still waits at most 5 us, an eighth of a tick
    # (measured: 43-48 cycles without the reads, 53-60 with them)
    assert int(st["isr_lat_max"]) <= 5 * F_CPU // 1_000_000, st
