"""Random events and faults against the supervisor (Hypothesis, stateful).

The machine drives the feeding net's supervisor on the ideal plant with random
signals (the net's labels and unknown ones), plant faults raised as plant
events, emergency stops from another thread, and random control steps.
Invariants: every marking is one the model checker reached; u8 is always
honoured (the event handled right after it was posted is that u8, and it
leaves the robot in X8 with the drives off, unless it already was there);
no event fires a transition the marking did not enable.
"""

from __future__ import annotations

import threading
from pathlib import Path

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from petri import why_not_enabled
from petri.io import load_net
from petri.statespace import explore
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, Supervisor
from robobk.supervisor.replay import replay_events

NET = load_net(Path(__file__).resolve().parents[2] / "models" / "feeding.net.yaml")
REACHABLE = set(explore(NET).markings)
LABELS = list(NET.labels) + ["bogus", "u12"]
FAULTS = ["stall", "limit", "collision", "link_lost", "estop_pressed", "pause_requested",
          "estop_released", "start_requested", "move_done"]


class SupervisorMachine(RuleBasedStateMachine):
    def __init__(self):
        super().__init__()
        self.plant = IdealPlant()
        actions = {p.action: Action for p in NET.places}
        self.sup = Supervisor(NET, self.plant, actions)
        self.checked = 0
        self.u8_pending = None

    @rule(signal=st.sampled_from(LABELS))
    def event(self, signal):
        self.sup.post(signal, source="hypothesis")
        self._process()

    @rule(signals=st.lists(st.sampled_from(LABELS), min_size=1, max_size=6))
    def burst_then_emergency(self, signals):
        for s in signals:
            self.sup.post(s, source="hypothesis")
        before = self.sup.marking
        th = threading.Thread(target=lambda: self.sup.post("u8", source="other thread"))
        th.start()
        th.join()
        n = len(self.sup.log.records)
        self._process()
        handled = [r for r in self.sup.log.records[n:] if r["kind"] in ("fire", "reject")]
        first = handled[0]
        assert first["event"]["signal"] == "u8"
        if self.sup.place_of(before) != "X8":          # X8 with whichever memory (from_X*)
            assert first["kind"] == "fire" and self.sup.place_of(first["marking"]) == "X8"
            assert not self.plant.drives_enabled

    @rule(fault=st.sampled_from(FAULTS))
    def plant_fault(self, fault):
        self.plant.inject(fault)
        self.sup.step(0.01)

    @rule(steps=st.integers(1, 50))
    def time_passes(self, steps):
        for _ in range(steps):
            self.sup.step(0.05)

    @precondition(lambda self: self.sup.place != "X8")
    @rule()
    def emergency_stop(self):
        self.sup.post("u8", source="button")
        self._process()
        assert self.sup.place == "X8" and not self.plant.drives_enabled

    def _process(self):
        n = len(self.sup.log.records)
        self.sup.process()
        self.new = self.sup.log.records[n:]

    @invariant()
    def marking_is_reachable(self):
        assert self.sup.marking in REACHABLE

    @invariant()
    def firings_were_enabled(self):
        recs = self.sup.log.records
        prev = None
        for r in recs[self.checked:]:
            if r["kind"] == "fire" and prev is not None:
                assert not why_not_enabled(NET, prev, r["transition"])
            if "marking" in r:
                prev = NET.marking(r["marking"])
        self.checked = max(0, len(recs) - 1)

    def teardown(self):
        # the run replays: the same events give the same firings
        assert replay_events(self.sup.log.records, NET).ok


SupervisorMachine.TestCase.settings = settings(
    max_examples=60, stateful_step_count=30, deadline=None,
    suppress_health_check=[HealthCheck.too_slow])
TestSupervisorMachine = SupervisorMachine.TestCase
