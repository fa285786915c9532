"""The watchdog chain of safety case H5 on the firmware in simavr: a hung supervisor loop
stops the link's heartbeat, so the firmware's watchdog disables the drives and latches its
alarm, and the host watchdog posts u8.

The meal is the one every runner assembles (``robobk.meal.assemble``) on
``SerialPlant("sim")``; X1's action is replaced by one that hangs the loop while the
simulated world's time runs on (the firmware's clock is granted from the hung thread in
10 ms slices, as time would pass on the arm).  Everything is measured in simulated time.
"""

from __future__ import annotations

import time

import pytest

from robobk.hardware import Alarm
from robobk.hardware.protocol_gen import F_CPU, WATCHDOG_MS
from robobk.meal import HOST_WATCHDOG_S, assemble, plan_meal
from robobk.sim.perception import SimulatedPerception
from robobk.supervisor import Action

#: how long the loop hangs (simulated seconds): past the host watchdog and the firmware's
HANG_S = HOST_WATCHDOG_S + WATCHDOG_MS / 1000 + 0.5


class HangTheLoop(Action):
    """The first tick blocks for HANG_S of the firmware's time, and until the host
    watchdog has had a look (its thread polls on the wall clock)."""

    def __init__(self, record):
        self.record = record

    def tick(self, ctx):
        if self.record:
            return
        sim, wd = ctx.plant.sim, ctx.supervisor.watchdog
        c0 = sim.clock.cycle
        self.record["hung_at"] = c0
        self.record["enabled_before"] = sim.status().enabled
        end = c0 + int(HANG_S * F_CPU)
        deadline = time.monotonic() + 120.0
        while sim.clock.cycle < end or not wd.tripped:
            assert time.monotonic() < deadline, "the hang did not end"
            sim.clock.grant_until(min(end, sim.clock.cycle + int(0.01 * F_CPU)))
            time.sleep(0.0003)
        st = sim.status()
        self.record["enabled_after"] = st.enabled
        self.record["drives_off_at"] = int(st.raw["en_change"])


@pytest.fixture(scope="module")
def hung_meal():
    from robobk.config.options import load_options
    from robobk.plants.serial import SerialPlant

    plan = plan_meal(bites=1, firmware=True)
    plant = SerialPlant("sim", options=load_options(None, plan.poses["home"]))
    record = {}
    try:
        a = assemble(plan, plant, perception=SimulatedPerception(),
                     actions=lambda table, meal: {**table, "search_food": lambda: HangTheLoop(record)})
        sup = a.supervisor
        sup.post("u1", source="user")
        t_end = sup.now() + 60.0
        while sup.place != "X8" and sup.now() < t_end:
            sup.step()
        for _ in range(10):                     # X8 settles: the firmware's STATUS after
            sup.step()
        status = plant._poll()
        sup.close()
        yield {"record": record, "sup": sup, "status": status, "trail": a.trail}
    finally:
        plant.close()


def test_a_hung_loop_ends_in_the_firmware_watchdog_alarm(hung_meal):
    r = hung_meal["record"]
    assert r, f"the loop never reached X1: {hung_meal['trail']}"
    assert r["enabled_before"], "the drives were off before the hang: the test could not fail"
    # the firmware disabled the drives by itself while the host was hung ...
    assert not r["enabled_after"], "the drives stayed on through a hung loop (heartbeat fed)"
    off_s = (r["drives_off_at"] - r["hung_at"]) / F_CPU
    # ... after the heartbeat had fed it past its own 250 ms (the heartbeat ran), and no later
    # than 250 ms after the loop's watchdog timeout stopped the heartbeat
    assert WATCHDOG_MS / 1000 + 0.05 < off_s <= HOST_WATCHDOG_S + WATCHDOG_MS / 1000 + 0.05, off_s
    # and latched its alarm: the firmware's watchdog, not anything the host sent afterwards
    assert hung_meal["status"]["alarm"] == Alarm.WATCHDOG
    assert not hung_meal["status"]["flags"] & 1


def test_a_hung_loop_gets_the_host_watchdogs_u8(hung_meal):
    sup = hung_meal["sup"]
    assert sup.place == "X8", hung_meal["trail"]
    fire = next(r for r in sup.log.records if r["kind"] == "fire" and r["marking"].get("X8"))
    assert fire["transition"].startswith("u8_X1") and fire["event"]["source"] == "watchdog"
    assert fire["event"]["data"]["quiet_s"] >= HOST_WATCHDOG_S
    # the firmware's own report followed: its WATCHDOG event became link_lost
    assert any(e.name == "link_lost" and e.data.get("source") == "firmware watchdog"
               for e in sup.plant_events)
