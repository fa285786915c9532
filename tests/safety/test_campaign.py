"""``robobk safety``: the fault campaign on a real Dask cluster, its checks, its shrinking.

The CI-sized campaign (48 scenarios on a local Dask cluster of two workers) must pass and
list every fault type the Drake plant injects; the same scenarios run in this process give
the same results record for record.  A campaign with limits no meal can keep fails, and
each failure is shrunk, logged and replayed by the command it prints.
"""

from __future__ import annotations

import json

import pytest

from petri import Net, Place, Transition
from robobk.campaign.checks import StepChecker
from robobk.campaign.engine import by_fault, run_chunk
from robobk.campaign.inject import CAMERA_LOST_REPORT_S, FaultyPlant
from robobk.campaign.runner import CampaignSettings
from robobk.campaign.scenarios import (Fault, Scenario, draw_scenario, fault_kinds_for,
                                       missing_faults)
from robobk.cli import main
from robobk.plants.base import CameraFrame
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Supervisor, SupervisorConfig

CI_SCENARIOS = 48


@pytest.fixture(scope="module")
def ci_campaign(tmp_path_factory):
    out = tmp_path_factory.mktemp("campaign")
    code = main(["safety", "--scenarios", str(CI_SCENARIOS), "--seed", "7", "--jobs", "2",
                 "--cluster", "local", "--out", str(out), "--quiet", "--json"])
    return code, out


def test_the_ci_campaign_passes_on_a_local_dask_cluster_and_lists_every_fault(ci_campaign,
                                                                              capsys):
    code, out = ci_campaign
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0, summary["violations"][:3]
    assert summary["scenarios"] == CI_SCENARIOS and summary["violations"] == []
    assert summary["workers"].startswith("Dask LocalCluster")
    assert list(summary["by_fault"]) == fault_kinds_for("drake")
    assert sum(v["scenarios"] for v in summary["by_fault"].values()) >= CI_SCENARIOS
    assert all(v["scenarios"] >= 1 for v in summary["by_fault"].values()), summary["by_fault"]
    assert summary["missing_faults"] == missing_faults("drake")
    # an e-stop or a stall stops the drives in the same control step (the plant's clock)
    assert summary["by_fault"]["estop"]["worst_stop_latency_s"] <= 0.005
    html = (out / "report.html").read_text()
    for kind in fault_kinds_for("drake") + missing_faults("drake"):
        assert kind in html
    assert html.count("<svg") == 4 and "http" not in html.split("<svg", 1)[0].lower()


def test_the_same_seed_gives_the_same_results_whatever_the_workers(ci_campaign):
    _, out = ci_campaign
    on_cluster = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert [r["index"] for r in on_cluster] == list(range(CI_SCENARIOS))
    here = run_chunk(7, [0, 5, 11, 29], CampaignSettings())
    for r in here:
        theirs = dict(on_cluster[r["index"]])
        mine = dict(r)
        theirs.pop("wall_s"), mine.pop("wall_s")
        assert json.loads(json.dumps(mine)) == theirs


def test_a_failing_campaign_is_shrunk_logged_and_replayed(tmp_path, capsys):
    from robobk.config.paths import SUPERVISOR_FILE

    strict = tmp_path / "strict.yaml"
    text = SUPERVISOR_FILE.read_text()
    # P12's limit exactly at the governed approach speed, with no numerical tolerance: the
    # governed spoon overshoots 0.03 m/s by a fraction of a mm/s, so every approach fails
    strict.write_text(text.replace("max_speed_near_face_mps: 0.05", "max_speed_near_face_mps: 0.03")
                      .replace("speed_tol_mps: 0.0001", "speed_tol_mps: 0.0"))
    out = tmp_path / "out"
    # scenario 2 of seed 1 reaches the face (a short turn-away mid-approach, then the bite)
    code = main(["safety", "--scenarios", "3", "--seed", "1", "--supervisor", str(strict),
                 "--out", str(out), "--quiet", "--json"])
    captured = capsys.readouterr()
    assert code == 1
    summary = json.loads(captured.out)
    assert any(v["check"] == "P12" for v in summary["violations"])
    fail = next(f for f in summary["failures"] if f["scenario"] == 2)
    assert fail["still_fails"] and fail["shrunk_faults"] == [] and \
        fail["shrunk_behaviour"] == "cooperative"      # a limit no approach keeps
    assert f"replay: {fail['replay']}" in captured.err
    log = fail["log"]
    assert main(["replay", log]) == 0
    assert main(["replay", log, "--rerun"]) == 1               # the failure is reproduced
    err = capsys.readouterr().err
    assert "rerun reproduces the failure" in err and "P12 at t=" in err


def _line_net(extra=()):
    return Net("line", [Place("a"), Place("b"), Place("c")],
               [Transition("ab", "go", ["a"], ["b"]), Transition("bc", "go2", ["b"], ["c"]),
                *extra], initial={"a": 1})


def test_the_checker_flags_firings_and_markings_the_checked_net_does_not_allow():
    jump = Transition("ac", "skip", ["a"], ["c"])
    sup = Supervisor(_line_net([jump]), config=SupervisorConfig(strict_bindings=False))
    ok = StepChecker(_line_net([jump]))
    strict = StepChecker(_line_net())          # the net the model checker was given
    sup.post("skip")
    sup.process()
    ok(sup), strict(sup)
    assert ok.violations == []
    assert [v["check"] for v in strict.violations] == ["firing"]
    assert "does not enable" in strict.violations[0]["message"] or \
        "does not have" in strict.violations[0]["message"]
    # a marking the model checker never reached (a memory fault) is flagged, and forced
    sup2 = Supervisor(_line_net(), config=SupervisorConfig(strict_bindings=False))
    c2 = StepChecker(_line_net())
    sup2.marking = (1, 1, 0)
    c2(sup2)
    assert [v["check"] for v in c2.violations] == ["reachable"]
    sup2.check_invariants()
    c2(sup2)
    assert "forced" in [v["check"] for v in c2.violations]


def _frames(t, q):
    return CameraFrame(t, None, {"mouth_visible": True, "mouth_px": (320.0, 240.0)})


def test_the_plant_layer_injects_camera_clock_and_power_faults():
    faults = [Fault("camera_frozen", 0.5, 0.5), Fault("camera_lost", 1.5, 1.0),
              Fault("false_face", 3.0, 1.0, size=40.0), Fault("clock_jump", 4.5, size=20.0),
              Fault("power_loss", 5.0, 1.0)]
    p = FaultyPlant(IdealPlant(frame_source=_frames), faults)
    seen = {}
    names = []
    for _ in range(700):
        p.advance(0.01)
        names += [(e.name, round(e.time, 3)) for e in p.events()]
        t = round(p.inner.now(), 2)
        seen[t] = p.camera_frame()
    assert seen[0.4].time == pytest.approx(0.4)
    assert seen[0.8].time == pytest.approx(0.5)            # frozen: the same old frame
    assert seen[1.2].time == pytest.approx(1.2)            # back
    assert seen[1.7] is None and seen[2.6].time == pytest.approx(2.6)
    lost = [t for n, t in names if n == "camera_lost"]
    assert lost == [pytest.approx(1.5 + CAMERA_LOST_REPORT_S, abs=0.011)]
    assert seen[3.5].truth["mouth_px"] == (360.0, 240.0) and seen[4.2].truth["mouth_px"] == (320.0, 240.0)
    assert p.now() == pytest.approx(p.inner.now() + 20.0)  # the clock jumped, the plant did not
    assert not p.drives_enabled and p.done
    assert [i["fault"] for i in p.injected if i["what"] == "start"] == [f.kind for f in faults]


def test_scenarios_are_drawn_from_the_seed_and_index_alone():
    a = [draw_scenario(3, i) for i in range(40)]
    assert a == [draw_scenario(3, i) for i in range(40)]
    assert a != [draw_scenario(4, i) for i in range(40)]
    assert all(1 <= len(s.faults) <= 3 for s in a)
    assert {k for s in a for k in s.kinds} <= set(fault_kinds_for("drake"))
    assert Scenario.from_dict(json.loads(json.dumps(a[5].to_dict()))) == a[5]
    assert by_fault([], "drake")["estop"] == {
        "scenarios": 0, "violations": 0, "worst_stop_latency_s": None,
        "min_mouth_distance_m": None, "peak_speed_near_face_mps": None}


@pytest.mark.parametrize("args, what", [
    (["--scenarios", "0"], "--scenarios: expected an integer within 1..100000, found 0"),
    (["--jobs", "0"], "--jobs: expected an integer within 1..{cpus} (the CPUs this machine gives this process), found 0"),
    (["--supervisor", "/nonexistent/sup.yaml"], "--supervisor: expected an existing file"),
    (["--cluster", "tcp://127.0.0.1:9", "--scenarios", "1"], "expected a running Dask scheduler"),
])
def test_bad_flags_exit_2_with_one_message(tmp_path, capsys, monkeypatch, args, what):
    from robobk.commands.safety import MAX_JOBS, local_cpus

    what = what.format(cpus=min(MAX_JOBS, local_cpus()))
    monkeypatch.setattr("robobk.campaign.engine.CONNECT_TIMEOUT_S", 2.0)
    assert main(["safety", "--out", str(tmp_path), "--quiet"] + args) == 2
    err = capsys.readouterr().err
    assert what in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_a_scenario_that_crashes_is_a_reported_failure_not_the_end_of_the_campaign(monkeypatch):
    import robobk.campaign.runner as runner

    def broken(*a, **k):
        raise ZeroDivisionError("a bug in an action")

    monkeypatch.setattr(runner, "_run", broken)
    r = runner.run_scenario(draw_scenario(1, 0))
    assert [v["check"] for v in r["violations"]] == ["crash"]
    assert "ZeroDivisionError: a bug in an action" in r["violations"][0]["message"]
    assert by_fault([r], "drake")[r["kinds"][0]]["violations"] == 1


def test_the_campaign_plant_renders_nothing_yet_reports_what_the_camera_would_see():
    from robobk.campaign import runner
    from robobk.errors import RobobkError
    from robobk.sim.person import PersonScript

    plan = runner._plan(CampaignSettings())
    plant = runner._drake_plant(plan, PersonScript())
    assert plant.sensor is None                       # no render engine to keep posed
    with pytest.raises(RobobkError, match="without a renderer"):
        plant.set_camera(True)
    plant.reset(plan.poses["detect"], PersonScript())
    plant.advance(0.2)
    frame = plant.camera_frame()
    assert frame.image is None and frame.truth["mouth_visible"]


@pytest.mark.parametrize("argv, words", [
    (["--scenarios", str(10**12)], "--scenarios: expected an integer within 1..100000, found 1000000000000"),
    (["--cluster", "local", "--jobs", "{over}"], "--jobs: expected an integer within 1..{cpus} (the CPUs"),
    (["--jobs", "1000"], "--jobs: expected an integer within 1..{cpus} (the CPUs"),
    (["--cluster", "tcp://127.0.0.1:1", "--jobs", "100000"], "--jobs: expected an integer within 1..256"),
])
def test_a_campaign_beyond_its_documented_size_is_refused_before_it_starts(tmp_path, capsys, argv, words):
    from robobk.commands.safety import local_cpus

    out = tmp_path / "out"
    argv = [a.format(over=local_cpus() + 1) for a in argv]
    code = main(["safety", *argv, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and words.format(cpus=local_cpus()) in err and "Traceback" not in err, err
    assert not out.exists()
