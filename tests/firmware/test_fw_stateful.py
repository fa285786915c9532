"""A Hypothesis state machine drives the simulated firmware with random commands and pins.

Invariants, checked after every rule once the firmware is at rest:

* the firmware never loses count of its own pulses: while homed, its position minus the
  harness' physical position is the offset fixed at homing, whatever stopped the moves
  (STOP, ESTOP, the abort pin, the watchdog);
* nothing steps while an alarm is latched or the drivers are off;
* an alarm means state ALARM and every joint unhomed; the drivers are off after ESTOP, the
  abort pin and the watchdog.
"""

from __future__ import annotations

import time

from .fil_helpers import LIMIT_AT, configure_fast, sim_link, sim_wait
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from robobk.hardware import Alarm, Command, Event, State
from robobk.hardware.sim import F_CPU, SimFirmware


class FirmwareMachine(RuleBasedStateMachine):
    def __init__(self):
        super().__init__()
        self.sim = SimFirmware(limit_at=LIMIT_AT)
        self.link = sim_link(self.sim, timeout=0.3)
        configure_fast(self.link)
        self.offset = None
        self.abort = False

    def teardown(self):
        self.link.close()
        self.sim.close()

    # -- helpers --------------------------------------------------------------------------
    def status(self):
        return self.link.command(Command.STATUS)

    def settle(self, timeout=20.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            s = self.status()
            if s["state"] not in (State.MOVING, State.HOMING):
                return s
            time.sleep(0.01)
        raise AssertionError(f"still busy after {timeout} s: {s}")

    # -- rules ------------------------------------------------------------------------------
    @rule()
    def enable(self):
        r = self.link.command(Command.ENABLE, check=False)
        s = self.status()
        assert ("error" in r) == (s["alarm"] != Alarm.NONE or self.abort)

    @precondition(lambda self: not self.abort)
    @rule()
    def home(self):
        s = self.settle()
        if s["alarm"] != Alarm.NONE or not s["flags"] & 1:
            return
        self.link.drain_events()
        self.link.command(Command.HOME, 0x0F)
        self.link.wait_event(Event.HOMED, timeout=20)
        fw = self.settle()
        phys = self.sim.status().pos
        self.offset = [fw[f"pos{i}"] - phys[i] for i in range(4)]

    @rule(goal=st.tuples(st.integers(20, 600), st.integers(20, 600), st.integers(20, 600),
                           st.integers(-400, 400)),
          wait=st.sampled_from([0.0, 0.05, 0.5]))
    def move(self, goal, wait):
        r = self.link.command(Command.MOVE, *goal, 0, check=False)
        s = self.status()
        if s["homed"] != 0x0F or s["alarm"] != Alarm.NONE:
            assert "error" in r
        time.sleep(wait)

    @rule()
    def stop(self):
        self.link.command(Command.STOP)

    @rule()
    def estop(self):
        self.link.command(Command.ESTOP)
        s = self.status()
        assert s["alarm"] != Alarm.NONE and not self.sim.status().enabled

    @rule(pressed=st.booleans())
    def abort_pin(self, pressed):
        self.sim.press_abort(pressed)
        self.abort = pressed
        if pressed:
            sim_wait(self.sim, 0.001)   # a few step ticks of simulated time
            assert not self.sim.status().enabled

    @rule()
    def reset_alarm(self):
        r = self.link.command(Command.RESET_ALARM, check=False)
        assert ("error" in r) == self.abort

    @rule()
    def disable(self):
        self.link.command(Command.DISABLE)
        assert not self.sim.status().enabled

    @rule()
    def go_silent(self):
        start = self.sim.status()
        self.link.stop_heartbeat()
        # 400 ms of *simulated* silence (the simulator may run slower than real time)
        deadline = time.monotonic() + 10
        while self.sim.status().cycle - start.cycle < 0.4 * F_CPU and time.monotonic() < deadline:
            time.sleep(0.02)
        self.link.start_heartbeat()
        enabled = start.enabled
        if enabled:
            assert self.status()["alarm"] != Alarm.NONE

    # -- invariants ------------------------------------------------------------------------
    @invariant()
    def counts_are_exact_and_halts_hold(self):
        s = self.settle()
        sim = self.sim.status()
        if s["alarm"] != Alarm.NONE:
            assert s["state"] == State.ALARM and s["homed"] == 0
        if s["homed"] == 0x0F and self.offset is not None:
            assert [s[f"pos{i}"] - sim.pos[i] for i in range(4)] == self.offset
        if s["homed"] != 0x0F:
            self.offset = None
        if s["alarm"] != Alarm.NONE or not sim.enabled:
            assert sim_wait(self.sim, 0.03).steps == sim.steps


FirmwareMachine.TestCase.settings = settings(
    max_examples=4, stateful_step_count=12, deadline=None,
    suppress_health_check=[HealthCheck.too_slow])
TestFirmwareMachine = FirmwareMachine.TestCase
