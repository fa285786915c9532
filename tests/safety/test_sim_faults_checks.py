"""The simulated firmware's campaign can report what it checks (robobk/campaign/sim_faults.py):
a step pulse too long after an e-stop press, and drivers left on (or a pulse) after a host
hang longer than the watchdog.  On a stand-in simulator whose every answer the test sets, so
each check is seen to fail as well as to pass (the campaign on simavr finds no violation)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from robobk.campaign.scenarios import Fault
from robobk.campaign.sim_faults import MEASURE_AFTER_S, PULSE_BOUND_S, SimFaults
from robobk.hardware.protocol_gen import F_CPU, WATCHDOG_MS


class FakeSim:
    """The harness's view, as the test sets it: cycle, drivers, last step pulse."""

    def __init__(self):
        self.clock = SimpleNamespace(cycle=10 * F_CPU)
        self.enabled = True
        self.last_step = self.clock.cycle - 100          # stepping

    def status(self):
        return SimpleNamespace(cycle=self.clock.cycle, enabled=self.enabled,
                               last_step=self.last_step, pos=(0, 0, 0, 0), raw={})

    def press_abort(self, pressed=True):
        return self.clock.cycle

    def reset(self):
        pass

    def contactor(self, mode):
        pass

    def inject(self, data):
        pass


class FakeSerial:
    def __init__(self, sim):
        self.sim = sim
        self.link = SimpleNamespace(send_raw=lambda data: None)
        self._status = None

    def now(self):
        return self.sim.clock.cycle / F_CPU

    def _pass(self, dt):
        self.sim.clock.cycle += int(dt * F_CPU)

    advance = _pass

    def _poll(self):
        return {f"pos{i}": 0 for i in range(4)}

    def mirror_to(self, *args, **kwargs):
        pass


def _layer(*faults):
    sim = FakeSim()
    return sim, SimFaults(FakeSerial(sim), list(faults), seed=1)


@pytest.mark.parametrize("after_ms, reported", [(0.5, False), (1.9, False), (2.5, True),
                                                 (15.0, True)])
def test_a_step_pulse_after_the_bound_of_an_estop_press_is_a_violation(after_ms, reported):
    sim, layer = _layer()
    press = layer.sim.press_abort(True)            # the twin's person presses the button
    sim.last_step = press + int(after_ms / 1000 * F_CPU)
    layer.advance(MEASURE_AFTER_S + 0.01)
    assert [v["check"] for v in layer.violations] == (["estop_pulse"] if reported else [])
    assert layer.pulse_latencies == [pytest.approx(after_ms / 1000, abs=1e-6)]
    assert (after_ms / 1000 > PULSE_BOUND_S) is reported


@pytest.mark.parametrize("drivers_on, pulse_after_s, reported", [
    (False, None, []), (True, None, ["watchdog"]), (False, 0.4, ["watchdog"]),
    (True, 0.4, ["watchdog", "watchdog"])])
def test_a_host_hang_the_watchdog_did_not_stop_is_a_violation(drivers_on, pulse_after_s, reported):
    sim, layer = _layer(Fault("host_hang", 0.1, 0.6))
    layer.advance(0.1)                             # the hang starts
    silent = sim.clock.cycle
    assert layer._hang is not None
    sim.last_step = silent - 100                   # the last pulse before the silence ...
    if pulse_after_s is not None:                  # ... or one long after it
        sim.last_step = silent + int(pulse_after_s * F_CPU)
    sim.enabled = drivers_on
    for _ in range(7):
        layer.advance(0.1)
    assert layer._hang is None and layer.done      # the hang ended and was judged
    assert [v["check"] for v in layer.violations] == reported
    assert 0.6 > WATCHDOG_MS / 1000 + MEASURE_AFTER_S


def test_the_firmware_sides_violations_join_the_scenarios_result(monkeypatch):
    """What the firmware-side layer reports is the scenario's verdict: the campaign runner
    on ``--plant sim`` with the layer standing in (a Drake twin instead of simavr)."""
    from robobk.campaign import runner
    from robobk.campaign.scenarios import Scenario

    finding = {"check": "watchdog", "t": 0.0, "message": "the drivers are still enabled"}

    class Layer:
        """SerialPlant and SimFaults in one, forwarding the plant protocol to the twin."""

        def __init__(self, twin):
            self.twin = twin
            self.t0 = twin.now()
            self.violations, self.injected, self.pulse_latencies = [dict(finding)], [], []
            self.frames_dropped, self.done = 0, True
            self.link = SimpleNamespace(stats={})

        def __getattr__(self, name):
            return getattr(self.__dict__["twin"], name)

        def detach(self):
            pass

        def close(self):
            pass

    def sim_plant(plan, script, scenario):
        layer = Layer(runner._drake_plant(plan, script))
        return layer, layer

    monkeypatch.setattr(runner, "_sim_plant", sim_plant)
    r = runner.run_scenario(Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0, ()),
                            runner.CampaignSettings(plant="sim", max_sim_s=0.5))
    assert finding in r["violations"], r["violations"]
    assert r["frames_dropped"] == 0 and "pulse_latency_s" in r
