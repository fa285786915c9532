"""The supervisor core: firing rule at run time, u8 pre-emption, timers, bindings, log, invariants."""

from __future__ import annotations

import json
import threading
from pathlib import Path

import numpy as np
import pytest

from petri import Net, Place, Transition
from petri.io import load_net
from robobk.errors import DataFileError
from robobk.plants import Plant
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import (Action, BindingError, JsonlLog, Supervisor, SupervisorConfig,
                               TimeoutSpec, broken_invariants, load_config, p_invariant_basis,
                               read_log)

ROOT = Path(__file__).resolve().parents[2]
NET = ROOT / "models" / "feeding.net.yaml"


@pytest.fixture(scope="module")
def feeding_net():
    return load_net(NET)


def lamp_net():
    """Three places, an ambiguous label 'both' and a u8 from every place."""
    return Net("lamp", [Place("off"), Place("on"), Place("stop")],
               [Transition("t_on", "go", ["off"], ["on"]),
                Transition("t_off", "halt", ["on"], ["off"]),
                Transition("both_a", "both", ["off"], ["on"]),
                Transition("both_b", "both", ["off"], ["stop"]),
                Transition("e_off", "u8", ["off"], ["stop"]),
                Transition("e_on", "u8", ["on"], ["stop"])], initial={"off": 1})


def loose():
    return SupervisorConfig(strict_bindings=False)


def drive(sup, *signals):
    for s in signals:
        sup.post(s)
    sup.process()
    return sup.place


# ---------------------------------------------------------------- invariants

#: the feeding net's P-invariants: one token over X0-X10; X8 and X9 each with one memory
#: (from_X1 ... from_X6: where the pause came from; from_X8: the stop)
FEEDING_INVARIANTS = [tuple([1] * 11 + [0] * 7), tuple([0] * 8 + [1, 1, 0] + [-1] * 7)]


def test_feeding_net_has_the_one_token_invariant(feeding_net):
    assert p_invariant_basis(feeding_net) == FEEDING_INVARIANTS


def test_invariant_basis_of_two_independent_cycles():
    net = Net("two", [Place(n) for n in "abcd"],
              [Transition("ab", inputs=["a"], outputs=["b"]), Transition("ba", inputs=["b"], outputs=["a"]),
               Transition("cd", inputs=["c"], outputs=["d"]),
               Transition("dc", inputs=["d"], outputs=["c"])], initial={"a": 1, "c": 1})
    basis = p_invariant_basis(net)
    assert sorted(basis) == [(0, 0, 1, 1), (1, 1, 0, 0)]
    y = np.array(basis)
    assert not (y @ net.incidence).any()


def test_invariant_basis_of_a_net_without_invariants_is_empty():
    net = Net("grow", [Place("a")], [Transition("g", inputs=["a"], outputs={"a": 2})], initial={"a": 1})
    assert p_invariant_basis(net) == []
    assert broken_invariants(net, (5,)) == []


# ---------------------------------------------------------------- firing rule

def test_a_meal_cycle_of_signals_walks_the_net(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    assert drive(sup, "u1", "food_located", "u2", "u3", "u4", "u5", "u6", "u7") == "X1"
    assert sup.fired[-1] == "u7_X7_X1"
    assert not sup.rejected


def test_an_event_the_marking_does_not_enable_is_rejected_and_logged(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    assert drive(sup, "u5", "u2", "bogus") == "X0"
    assert sup.fired == []
    assert [r["event"]["signal"] for r in sup.rejected] == ["u5", "u2", "bogus"]
    assert all(r["reason"] == "not enabled" and r["marking"] == {"X0": 1} for r in sup.rejected)


def test_u8_pre_empts_everything_queued(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    drive(sup, "u1", "food_located")
    for s in ("u2", "u3", "u4"):
        sup.post(s)
    sup.post("u8", source="button")
    sup.process()
    assert sup.fired[-1] == "u8_X2_X8"
    assert sup.place == "X8"
    assert [r["event"]["signal"] for r in sup.rejected] == ["u2", "u3", "u4"]


def test_u8_posted_from_another_thread_jumps_the_queue(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    for _ in range(2000):
        sup.post("u2")                      # all rejected in X0: a long queue
    order = []
    sup.add_listener(lambda kind, rec: order.append(rec["event"]["signal"]))
    t = threading.Thread(target=lambda: sup.post("u8", source="thread"))
    first = sup.queue.get()                 # the supervisor is busy with the first event...
    t.start()
    t.join()
    sup.handle(first)
    sup.process()                           # ...and the u8 comes next, before 1999 others
    assert order[:2] == ["u2", "u8"]
    assert sup.place == "X8"


def test_many_threads_posting_lose_no_event(feeding_net):
    sup = Supervisor(feeding_net, config=loose())

    def spam():
        for _ in range(500):
            sup.post("u3")

    threads = [threading.Thread(target=spam) for _ in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert sup.process() == 2000
    seqs = [r["event"]["seq"] for r in sup.rejected]
    assert sorted(seqs) == seqs and len(set(seqs)) == 2000


def test_an_ambiguous_event_is_rejected_and_stops_the_robot():
    plant = IdealPlant()
    sup = Supervisor(lamp_net(), plant, config=loose())
    drive(sup, "both")
    assert sup.rejected[0]["reason"] == "ambiguous"
    assert sorted(sup.rejected[0]["candidates"]) == ["both_a", "both_b"]
    assert sup.place == "stop" and sup.fired == ["e_off"]
    assert not plant.drives_enabled


# ---------------------------------------------------------------- bindings and timers

class Recorder(Action):
    """A test action that records what the supervisor asks of it."""

    def __init__(self, log):
        self.log = log

    def start(self, ctx):
        self.log.append(("start", ctx.place))

    def cancel(self, ctx):
        self.log.append(("cancel", ctx.place))


def test_entering_starts_and_leaving_cancels_the_bound_actions(feeding_net):
    calls = []
    names = {p.action for p in feeding_net.places}
    actions = {n: (lambda: Recorder(calls)) for n in names}
    sup = Supervisor(feeding_net, IdealPlant(), actions)
    drive(sup, "u1", "food_located", "u10")
    assert calls == [("start", "X0"), ("cancel", "X0"), ("start", "X1"), ("cancel", "X1"),
                     ("start", "X2"), ("cancel", "X2"), ("start", "X9")]


def test_a_place_naming_an_unknown_action_is_an_error(feeding_net):
    with pytest.raises(BindingError, match="place 'X0' binds to action 'park'"):
        Supervisor(feeding_net, IdealPlant(), {})


def test_a_binding_override_and_a_timeout_for_an_unknown_place_are_checked(feeding_net):
    with pytest.raises(BindingError, match="no such place"):
        Supervisor(feeding_net, config=SupervisorConfig(strict_bindings=False,
                                                        timeouts={"X99": TimeoutSpec(1.0, "u11")}))


def test_the_nets_place_timeout_fires_its_signal(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    drive(sup, "u1")
    for _ in range(999):                    # 9.99 s of the 10 s X1 timeout
        sup.step(0.01)
    assert sup.place == "X1"
    sup.step(0.01)
    sup.step(0.01)
    assert sup.place == "X10"
    rec = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert rec["event"]["source"] == "timeout:X1" and rec["transition"] == "u11_X1_X10"


def test_a_configured_timeout_overrides_the_nets_and_leaving_disarms_it(feeding_net):
    cfg = SupervisorConfig(strict_bindings=False, timeouts={"X1": TimeoutSpec(0.5, "u10")})
    sup = Supervisor(feeding_net, config=cfg)
    drive(sup, "u1")
    for _ in range(60):
        sup.step(0.01)
    assert sup.place == "X9"
    sup2 = Supervisor(feeding_net, config=cfg)
    drive(sup2, "u1", "food_located")       # left X1 before its timer ran out
    for _ in range(100):
        sup2.step(0.01)
    assert sup2.place == "X2" and not sup2.rejected


def test_plant_events_map_to_signals(feeding_net):
    names = {p.action for p in feeding_net.places}
    plant = IdealPlant()
    sup = Supervisor(feeding_net, plant, {n: Action for n in names})
    drive(sup, "u1", "food_located")
    plant.inject("stall", joint="J2")
    sup.step()
    assert sup.place == "X8" and not plant.drives_enabled
    plant.inject("estop_released")
    sup.step()
    plant.inject("start_requested")
    sup.step()
    assert sup.fired[-3:] == ["u8_X2_X8", "u9_X8_X9", "u1_X9_X0"]


class Chain(Action):
    """Starts a move on entry and another after each ``move_done``."""

    def __init__(self, starts):
        self.starts = starts

    def _go(self, ctx):
        from robobk.motion import trapezoid
        q = np.array(ctx.plant.joint_state().q)
        self.starts.append(ctx.now())
        self.mid = ctx.plant.move(trapezoid(q, q + np.array([0.01, 0.0, 0.0, 0.0])))

    def start(self, ctx):
        self._go(ctx)

    def on_plant_event(self, ctx, ev):
        if ev.name == "move_done":
            self._go(ctx)


def test_a_plant_fault_stops_the_robot_before_an_action_reacts_to_the_same_step():
    starts = []
    plant = IdealPlant()
    sup = Supervisor(lamp_net(), plant,
                     config=SupervisorConfig(strict_bindings=False, bindings={"off": "chain"}),
                     actions={"chain": lambda: Chain(starts)})
    duration = plant._move["traj"].duration
    while plant.now() + plant.step_s < duration - 1e-9:
        sup.step(plant.step_s)
    assert len(starts) == 1 and plant.joint_state().moving
    plant.inject("estop_pressed")
    sup.step(plant.step_s)                  # estop_pressed and move_done arrive in one step
    assert sup.place == "stop" and plant.estops == 1 and not plant.drives_enabled
    assert len(starts) == 1, "an action started a move after the e-stop was pressed"


def test_the_ideal_plant_meets_the_protocol():
    from .plant_protocol import protocol_mismatches

    plant = IdealPlant()
    assert isinstance(plant, Plant) and protocol_mismatches(plant) == []

    # the check can fail: each of these passes isinstance, and none is a plant
    class NoTag(IdealPlant):
        def move(self, trajectory):             # the supervisor passes tag=
            return super().move(trajectory)

    class PlainDrives(IdealPlant):
        drives_enabled = True                   # not a property: never changes

    class TwoArgs(IdealPlant):
        def advance(self, dt, substeps):        # the supervisor passes dt only
            return super().advance(dt)

    for bad, what in ((NoTag, "move"), (PlainDrives, "drives_enabled"), (TwoArgs, "advance")):
        found = protocol_mismatches(bad())
        assert isinstance(bad(), Plant) and [m.split("(")[0].split()[0] for m in found] == [what]


# ---------------------------------------------------------------- invariant check at run time

def test_a_marking_off_the_invariant_forces_the_emergency_and_halts(feeding_net):
    plant = IdealPlant()
    names = {p.action for p in feeding_net.places}
    sup = Supervisor(feeding_net, plant, {n: Action for n in names})
    drive(sup, "u1")
    assert sup.inject_marking({"X1": 1, "X5": 1}) is False
    assert sup.place == "X8" and sup.halted
    assert plant.estops >= 1 and not plant.drives_enabled
    forced = [r for r in sup.log.records if r["kind"] == "forced"][0]
    assert forced["marking_before"] == {"X1": 1, "X5": 1}
    assert forced["broken"][0]["found"] == 2 and forced["broken"][0]["expected"] == 1
    drive(sup, "u9")
    assert sup.rejected[-1]["reason"] == "halted" and sup.place == "X8"


def test_an_estop_the_net_cannot_take_still_stops_the_robot(tmp_path):
    # a net that forgot the u8 arc of one place: the e-stop must not be ignored there
    net = Net("gap", [Place("idle"), Place("moving"), Place("stop")],
              [Transition("go", "go", ["idle"], ["moving"]),
               Transition("e_idle", "u8", ["idle"], ["stop"])], initial={"idle": 1})
    plant = IdealPlant()
    log = tmp_path / "log.jsonl"
    sup = Supervisor(net, plant, config=loose(), log=JsonlLog(log))
    drive(sup, "go")
    assert sup.place == "moving" and plant.drives_enabled
    drive(sup, "u8", "go")
    assert plant.estops == 1 and not plant.drives_enabled
    assert sup.place == "stop" and sup.halted
    assert [r["reason"] for r in sup.rejected] == ["not enabled", "halted"]
    sup.close()
    forced = [r for r in read_log(log) if r["kind"] == "forced"]
    assert forced[0]["reason"] == "emergency not enabled"
    from robobk.supervisor.replay import replay_events
    res = replay_events(read_log(log), net)
    assert res.ok, res.describe()
    drive(sup2 := Supervisor(net, IdealPlant(), config=loose()), "u8")
    assert sup2.place == "stop" and not sup2.halted          # the modelled e-stop still just fires
    drive(sup2, "u8")
    assert not sup2.halted                                   # and a second one in stop is harmless


def test_a_sound_marking_passes_the_check(feeding_net):
    sup = Supervisor(feeding_net, config=loose())
    assert sup.inject_marking({"X4": 1}) is True
    assert not sup.halted


# ---------------------------------------------------------------- the log

def test_the_jsonl_log_records_every_event_with_both_clocks(feeding_net, tmp_path):
    path = tmp_path / "run.jsonl"
    sup = Supervisor(feeding_net, IdealPlant(), {p.action: Action for p in feeding_net.places},
                     log=JsonlLog(path))
    for s in ("u1", "u5", "u8"):
        drive(sup, s)
    sup.close()
    recs = read_log(path)
    kinds = [r["kind"] for r in recs]
    assert kinds[0] == "start" and kinds[-1] == "end"
    handled = [r for r in recs if r["kind"] in ("fire", "reject")]
    assert [r["event"]["signal"] for r in handled] == ["u1", "u5", "u8"]
    for r in handled:
        assert {"mono", "wall", "t", "marking", "plant"} <= set(r)
        assert r["plant"]["drives"] in (True, False)
    assert recs[0]["net_sha256"] and recs[0]["invariants"] == [list(y) for y in FEEDING_INVARIANTS]
    assert [r["seq"] for r in recs] == list(range(1, len(recs) + 1))


def test_a_log_is_never_appended_to(feeding_net, tmp_path):
    path = tmp_path / "run.jsonl"
    sup = Supervisor(feeding_net, config=loose(), log=JsonlLog(path))
    drive(sup, "u1")
    sup.close()
    before = path.read_bytes()
    with pytest.raises(DataFileError, match="a log is never appended to"):
        JsonlLog(path)
    assert path.read_bytes() == before
    with pytest.raises(DataFileError, match="found a directory"):
        JsonlLog(tmp_path)


def test_a_malformed_log_line_is_reported_with_its_line(tmp_path):
    p = tmp_path / "bad.jsonl"
    p.write_text('{"kind": "start"}\n{"kind": "fire", \n')
    with pytest.raises(DataFileError, match=r"bad.jsonl, line 2: expected one JSON object per line"):
        read_log(p)


# ---------------------------------------------------------------- configuration file

def test_the_default_configuration_loads():
    cfg = load_config()
    assert cfg.emergency_label == "u8"
    assert cfg.timeouts["X6"].signal == "u6"


@pytest.mark.parametrize("text, where, what", [
    ("supervisor:\n  timeouts:\n    X6: {seconds: -1.0, signal: u6}\n", "line 3", "seconds"),
    ("supervisor:\n  emergency_lable: u8\n", "line 2", "unknown key 'emergency_lable'"),
    ("supervisor:\n  period_s: fast\n", "line 2", "a number"),
])
def test_a_bad_configuration_names_file_and_line(tmp_path, text, where, what):
    p = tmp_path / "sup.yaml"
    p.write_text(text)
    with pytest.raises(DataFileError) as err:
        load_config(p)
    msg = str(err.value)
    assert str(p) in msg and where in msg and what in msg


# ---------------------------------------------------------------- watchdog

def test_the_watchdog_stops_the_robot_when_the_loop_goes_quiet(feeding_net):
    """A manual clock stands in for the monotonic one: the test waits on the watchdog's own
    polls (events), never on wall-clock time."""
    import threading
    import time

    from robobk.supervisor import Watchdog

    class Clock:
        def __init__(self):
            self.t, self.polls = 0.0, 0

        def __call__(self):
            if threading.current_thread().name == "robobk-watchdog":
                self.polls += 1
            return self.t

    def polled(n):                          # wait until the watchdog has looked n more times
        start, deadline = clock.polls, time.monotonic() + 30.0
        while clock.polls < start + n:
            assert time.monotonic() < deadline, "the watchdog thread stopped polling"
            time.sleep(0.001)

    clock = Clock()
    plant = IdealPlant()
    sup = Supervisor(feeding_net, plant, {p.action: Action for p in feeding_net.places})
    drive(sup, "u1", "food_located")
    with Watchdog(sup, timeout_s=0.05, clock=clock) as wd:
        for _ in range(20):                 # a live loop keeps it quiet
            clock.t += 0.01
            wd.kick()
            sup.step()
            polled(1)
        assert not wd.tripped and sup.place == "X2"
        clock.t += 0.049                    # just under the timeout: still quiet
        polled(2)
        assert not wd.tripped
        clock.t += 0.25                     # the loop hangs
        polled(2)
    assert wd.tripped
    sup.step()
    assert sup.place == "X8" and not plant.drives_enabled
    fire = [r for r in sup.log.records if r["kind"] == "fire"][-1]
    assert fire["transition"] == "u8_X2_X8" and fire["event"]["source"] == "watchdog"


# ---------------------------------------------------------------- the firing rule

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from petri import enabled, fire, why_not_enabled  # noqa: E402
from petri.packing import packed_successors  # noqa: E402


@st.composite
def small_nets(draw):
    """Random nets over three places with weights, inhibitors, capacities and self-loops."""
    names = ["a", "b", "c"]
    places = [Place(p, capacity=draw(st.one_of(st.none(), st.integers(1, 3)))) for p in names]

    def arcs():
        chosen = draw(st.lists(st.sampled_from(names), unique=True, max_size=3))
        return {p: draw(st.integers(1, 2)) for p in chosen}

    ts = [Transition(f"t{k}", draw(st.sampled_from(["x", "y"])), arcs(), arcs(), arcs())
          for k in range(draw(st.integers(1, 4)))]
    m = {p.name: draw(st.integers(0, p.capacity or 3)) for p in places}
    return Net("random", places, ts, initial=m)


@settings(max_examples=100, deadline=None)
@given(small_nets())
def test_the_supervisor_enables_exactly_what_the_net_library_enables(net):
    # the supervisor fires through the net's one compiled rule (petri.firing.Rule); it must
    # agree with the rule as the library states it arc by arc (why_not_enabled) and with the
    # model checker's packed kernels, both on enabling and on the marking a firing leaves
    sup = Supervisor(net, config=SupervisorConfig(strict_bindings=False, check_invariants=False))
    m0 = net.initial_marking
    got = set(sup.enabled_for("x")) | set(sup.enabled_for("y"))
    assert got == {t.name for t in net.transitions if not why_not_enabled(net, m0, t.name)}
    assert got == set(enabled(net, m0))
    kernel = {net.transitions[t].name: m for t, m in packed_successors(net, m0)}
    assert got == set(kernel)
    for name in sorted(got):
        s = Supervisor(net, config=SupervisorConfig(strict_bindings=False, check_invariants=False))
        s.post(net.transition(name).signal)
        s.process()
        if s.fired == [name]:  # the only one its signal enables
            assert s.marking == kernel[name] == fire(net, m0, name)


def test_a_pause_without_its_memory_is_a_broken_invariant_and_forces_the_stop(feeding_net):
    # X9 must always remember where it was entered from (X8 + X9 = the from_X* places): a
    # memory lost, or a second one, is a corrupted state like a second token
    plant = IdealPlant()
    names = {p.action for p in feeding_net.places if p.action}
    sup = Supervisor(feeding_net, plant, {n: Action for n in names})
    drive(sup, "u1", "u10")
    assert sup.place == "X9" and sup.marking_dict() == {"X9": 1, "from_X1": 1}
    assert sup.place_of({"X9": 1, "from_X1": 1}) == "X9"
    assert sup.inject_marking({"X9": 1}) is False
    assert sup.halted and sup.place == "X8" and sup.marking_dict() == {"X8": 1, "from_X8": 1}
    sup2 = Supervisor(feeding_net, IdealPlant(), {n: Action for n in names})
    assert sup2.inject_marking({"X9": 1, "from_X1": 1, "from_X5": 1}) is False and sup2.halted


def test_a_second_stop_after_a_stopped_pause_keeps_the_stop_it_is_in(feeding_net):
    # a pause at the face, then a stop (X9 -> X8 keeps the pause's memory until the
    # release), then the load cell's own stop: the arm is stopped already, so the second u8
    # is refused as not enabled and the marking stays
    plant = IdealPlant()
    names = {p.action for p in feeding_net.places if p.action}
    sup = Supervisor(feeding_net, plant, {n: Action for n in names})
    sup.inject_marking({"X6": 1})
    drive(sup, "u10")
    drive(sup, "u8")
    assert sup.marking_dict() == {"X8": 1, "from_X6": 1}
    drive(sup, "u8")
    assert sup.marking_dict() == {"X8": 1, "from_X6": 1}
    assert sup.rejected[-1]["reason"] == "not enabled"
    # not forced: a forced stop refuses every later event, the caregiver's release included
    assert not sup.halted
    drive(sup, "u9")
    assert sup.marking_dict() == {"X9": 1, "from_X8": 1}
