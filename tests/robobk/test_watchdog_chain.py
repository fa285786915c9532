"""The host side of the watchdog chain (safety case H5): when the host watchdog fires, that
every runner's assembly starts it on the plant's clock, and that a hung loop ends in u8.

Clocks are controllable (a manual clock, or the plant's simulated time): the tests wait on
the watchdog thread's own polls, never on an amount of wall-clock time.
"""

from __future__ import annotations

import threading
import time

import pytest

from robobk.meal import HOST_WATCHDOG_S, assemble, plan_meal
from robobk.sim.perception import SimulatedPerception
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, Supervisor, SupervisorConfig, Watchdog


class ManualClock:
    """Seconds that pass only when the test says so; counts the watchdog thread's looks."""

    def __init__(self):
        self.t, self.polls = 0.0, 0

    def __call__(self):
        if threading.current_thread().name == "robobk-watchdog":
            self.polls += 1
        return self.t

    def polled(self, n=1, wall_limit=30.0):
        """Wait until the watchdog thread has looked ``n`` more times."""
        start, deadline = self.polls, time.monotonic() + wall_limit
        while self.polls < start + n:
            assert time.monotonic() < deadline, "the watchdog thread stopped polling"
            time.sleep(0.0005)


def _net():
    from petri import Net, Place, Transition

    return Net("n", [Place("run"), Place("stop")],
               [Transition("e", "u8", ["run"], ["stop"]), Transition("back", "u9", ["stop"], ["run"])],
               initial={"run": 1})


@pytest.fixture(scope="module")
def plan():
    return plan_meal(bites=1)


@pytest.mark.parametrize("timeout", [0.05, 0.2])
def test_the_host_watchdog_fires_at_its_timeout_not_later(timeout):
    """Measured on a manual clock in steps of a 20th of the timeout, with a look of the
    watchdog after each: it stays quiet below its timeout and fires within one step past
    it (a watchdog firing at 1.5x or 2x its timeout fails here)."""
    clock = ManualClock()
    sup = Supervisor(_net(), config=SupervisorConfig(strict_bindings=False))
    step = timeout / 20
    with Watchdog(sup, timeout_s=timeout, clock=clock) as wd:
        wd.kick()
        fired_at = None
        for i in range(1, 41):                  # up to 2x the timeout after the last kick
            clock.t = i * step
            clock.polled(2)                     # it has looked at least once at this time
            if wd.tripped:
                fired_at = clock.t
                break
    assert fired_at is not None, f"the watchdog did not fire within 2x its timeout {timeout} s"
    assert timeout - 1e-9 <= fired_at <= timeout + step + 1e-9, (fired_at, timeout)
    assert sup.process() == 1 and sup.place == "stop"
    fire = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert fire["event"]["source"] == "watchdog"
    assert timeout - 1e-9 <= fire["event"]["data"]["quiet_s"] <= timeout + step + 1e-4


def test_alive_holds_until_the_timeout_and_a_kick_rearms_the_watchdog():
    clock = ManualClock()
    sup = Supervisor(_net(), config=SupervisorConfig(strict_bindings=False))
    wd = Watchdog(sup, timeout_s=0.125, clock=clock)
    clock.t = 5.0
    assert wd.alive()                           # no loop yet: nothing to hang
    with wd:
        clock.t = 5.124
        assert wd.alive()
        clock.t = 5.125
        assert not wd.alive()                   # the link's heartbeat stops here
        clock.polled(2)
        assert wd.tripped
        sup.process()
        assert sup.place == "stop"
        _ = sup.post("u9")
        sup.process()
        wd.kick()                               # the loop came back: armed again
        assert wd.alive() and sup.place == "run"
        clock.t += 0.25                         # and hangs a second time
        clock.polled(2)
        assert sup.process() == 1 and sup.place == "stop"


class _HangOnce(Action):
    """Blocks the loop in its first tick while the world's (the plant's) time runs on,
    until the watchdog fired or 10 s of wall time passed."""

    def start(self, ctx):
        self.hung = ctx.supervisor.__dict__.setdefault("_test_hung", [])

    def tick(self, ctx):
        if self.hung:
            return
        self.hung.append(ctx.now())
        wd, deadline = ctx.supervisor.watchdog, time.monotonic() + 10.0
        while not wd.tripped and time.monotonic() < deadline:
            ctx.plant.advance(0.01)
            time.sleep(0.0005)


def test_the_assembly_starts_the_host_watchdog_on_the_plants_clock(plan):
    """Every runner (simulate, run, serve, the campaign) builds its supervisor with
    robobk.meal.assemble: the watchdog is there, on the plant's clock, started by the loop's
    first step, kicked at every step and stopped with the supervisor; a loop hung in X1
    gets its u8 from it."""
    plant = IdealPlant(q0=plan.poses["home"])
    a = assemble(plan, plant, actions=lambda table, meal: {**table, "search_food": _HangOnce},
                 perception=SimulatedPerception())
    sup = a.supervisor
    wd = sup.watchdog
    assert isinstance(wd, Watchdog) and wd.timeout_s == HOST_WATCHDOG_S
    assert wd.clock == plant.now and not wd.started
    sup.post("u1", source="user")
    for _ in range(50):
        sup.step()
        if sup.place == "X8":
            break
    assert wd.started and wd.tripped
    assert sup.place == "X8", a.trail
    fire = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert fire["transition"].startswith("u8_X1") and fire["event"]["source"] == "watchdog"
    assert fire["event"]["data"]["quiet_s"] >= HOST_WATCHDOG_S
    sup.close()
    assert not wd._thread.is_alive()


def test_a_live_loop_never_trips_the_host_watchdog(plan):
    """A whole meal on the ideal plant, kicked at every step: no u8 from the watchdog."""
    from robobk.meal import meal_ended

    plant = IdealPlant(q0=plan.poses["home"])
    a = assemble(plan, plant, perception=SimulatedPerception())
    sup = a.supervisor
    sup.post("u1", source="user")
    sup.run(meal_ended(plant, 0.5), 300.0)
    # kicked at the last step, on the plant's clock (its thread looks on the wall clock, and a
    # meal on the ideal plant may end before it looks: this is the check that cannot miss)
    assert plant.now() > 10 * sup.watchdog.timeout_s and sup.watchdog.alive()
    sup.close()
    assert sup.watchdog.started and not sup.watchdog.tripped
    assert not [r for r in sup.log.records if r.get("event", {}).get("source") == "watchdog"]


def test_the_panel_assembly_has_the_host_watchdog():
    from robobk.panel.assembly import assemble as panel_assemble

    asm = panel_assemble(plant="ideal", bites=1)
    try:
        wd = asm.supervisor.watchdog
        assert isinstance(wd, Watchdog) and wd.clock == asm.plant.now
        asm.supervisor.step()
        assert wd.started and wd._thread.is_alive()
    finally:
        asm.supervisor.close()
        asm.close()


def test_the_link_heartbeat_beats_on_its_clock_and_only_while_the_loop_is_alive():
    """The heartbeat's period is measured on the link's clock (the firmware's: simulated
    under simavr), not the wall clock, and once gated it beats only while the loop is
    alive: a hung loop lets the firmware's watchdog fire."""
    import os
    import select

    from robobk.hardware import FrameDecoder, Link

    class LinkClock(ManualClock):
        def __call__(self):
            if threading.current_thread().name == "robobk-link-hb":
                self.polls += 1
            return self.t

    def frames(fd):
        dec, out = FrameDecoder(), []
        while select.select([fd], [], [], 0)[0]:
            out += dec.feed(os.read(fd, 4096))
        return out

    def wait_frame(fd):
        deadline = time.monotonic() + 30.0
        while not select.select([fd], [], [], 0.01)[0]:
            assert time.monotonic() < deadline, "expected a heartbeat PING, found none"
        return frames(fd)

    clock, alive = LinkClock(), [True]
    master, slave = os.openpty()
    try:
        link = Link(os.ttyname(slave), heartbeat=None, handshake=False, timeout=0.05,
                    retries=0, reconnect=False, clock=clock)
        try:
            def gate():                         # counts the heartbeat's looks too
                clock.polls += 1
                return alive[0]

            link.gate_heartbeat(gate)
            link.start_heartbeat(0.1)
            clock.t = 0.099                     # just under the period on the link's clock,
            clock.polled(20)                    # however much wall time passes
            assert frames(master) == []
            clock.t = 0.1
            assert wait_frame(master)           # the period is reached: a PING
            alive[0] = False                    # the loop hangs
            clock.polled(2)
            frames(master)                      # (what was in flight)
            clock.t = 10.0
            clock.polled(20)
            assert frames(master) == [], "the heartbeat fed the firmware through a hung loop"
            alive[0] = True                     # the loop is back
            assert wait_frame(master)
        finally:
            link.close()
    finally:
        os.close(master)
        os.close(slave)
