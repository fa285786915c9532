"""Helpers shared by the firmware-in-the-loop tests."""

from __future__ import annotations

import time

from robobk.hardware import Command, Config, Event

# switches close a few steps below the power-on position: homing takes milliseconds
LIMIT_AT = {0: -30, 1: -20, 2: -10}


def configure_fast(link, speed=4000, accel=40000):
    """Fast moves and fast homing so each test spends milliseconds of simulated time."""
    for ax in range(4):
        link.command(Command.SET_CONFIG, Config.MAX_SPEED, ax, speed)
        link.command(Command.SET_CONFIG, Config.ACCEL, ax, accel)
    for ax in range(3):
        link.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, 2000)
        link.command(Command.SET_CONFIG, Config.HOMING_PULLOFF, ax, 10)


def home_all(link, timeout=3.0):
    link.command(Command.ENABLE)
    link.command(Command.HOME, 0x0F)
    return link.wait_event(Event.HOMED, timeout=timeout)


def wait_idle(link, timeout=3.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        st = link.command(Command.STATUS)
        if st["state"] != 1 and st["queue"] == 0:
            return st
        time.sleep(0.01)
    raise AssertionError(f"firmware still moving after {timeout} s: {st}")
