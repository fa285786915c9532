"""Helpers shared by the firmware-in-the-loop tests."""

from __future__ import annotations

import time

from robobk.hardware import Command, Config, Event

# switches close a few steps below the power-on position: homing takes milliseconds
LIMIT_AT = {0: -30, 1: -20, 2: -10}


def sim_link(sim, **kw):
    """A :class:`~robobk.hardware.Link` to ``sim`` whose heartbeat is timed on the simulated
    clock: the firmware measures the line's silence in simulated time, which on a loaded host
    runs slower (or, catching up, faster) than the wall clock."""
    from robobk.hardware import Link

    return Link(sim.port, clock=lambda: sim.clock.seconds, **kw)


def configure_fast(link, speed=4000, accel=40000):
    """Fast moves and fast homing so each test spends milliseconds of simulated time."""
    for ax in range(4):
        link.command(Command.SET_CONFIG, Config.MAX_SPEED, ax, speed)
        link.command(Command.SET_CONFIG, Config.ACCEL, ax, accel)
    for ax in range(3):
        link.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, 2000)
        link.command(Command.SET_CONFIG, Config.HOMING_PULLOFF, ax, 10)


def home_all(link, timeout=20.0):
    link.command(Command.ENABLE)
    link.command(Command.HOME, 0x0F)
    return link.wait_event(Event.HOMED, timeout=timeout)


def wait_idle(link, timeout=20.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        st = link.command(Command.STATUS)
        if st["state"] != 1 and st["queue"] == 0:
            return st
        time.sleep(0.01)
    raise AssertionError(f"firmware still moving after {timeout} s: {st}")


def sim_wait(sim, seconds, wall_limit=None):
    """Wait until ``seconds`` of *simulated* time have passed; returns the status then.

    On a loaded host the simulator runs slower than real time, so a wall-clock sleep may
    cover no simulated time at all (and a check after it could not fail).  The wait is
    bounded by a generous wall-clock limit.
    """
    from robobk.hardware.sim import F_CPU

    st = sim.status()
    end = st.cycle + int(seconds * F_CPU)
    limit = wall_limit or max(20.0, 40.0 * seconds)
    deadline = time.monotonic() + limit
    while st.cycle < end:
        if time.monotonic() > deadline:
            raise AssertionError(f"the simulator did not advance {seconds} s in {limit:.0f} s "
                                 "of wall time")
        time.sleep(min(0.005, seconds))
        st = sim.status()
    return st


def sim_quiet(sim, rx_at_least, seconds, wall_limit=20.0):
    """Wait until the MCU has received ``rx_at_least`` bytes in all (the harness' ``rx``
    counter) and then ``seconds`` of simulated line silence; returns the status then."""
    from robobk.hardware.sim import F_CPU

    deadline = time.monotonic() + wall_limit
    while True:
        st = sim.status()
        rx, last = int(st.raw["rx"]), int(st.raw["rx_last"])
        if rx >= rx_at_least and st.cycle - last >= seconds * F_CPU:
            return st
        if time.monotonic() > deadline:
            raise AssertionError(f"expected {rx_at_least} bytes and {seconds} s of simulated "
                                 f"silence, found {rx} bytes, {(st.cycle - last) / F_CPU:.4f} s")
        time.sleep(0.003)
