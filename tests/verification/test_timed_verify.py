"""Timed verification of the feeding net (verification.timing) and of a logged meal
(robobk.timedlog, ``robobk replay --timed``)."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from petri.errors import NetFileError
from petri.io import load_net
from petri.timed import replay_timed, time_value
from robobk.cli import main
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, JsonlLog, Supervisor, load_config
from verification.properties import load_properties
from verification.timing import check_timed, timed_model, timing_source

ROOT = Path(__file__).resolve().parents[2]
NET = ROOT / "models" / "feeding.net.yaml"
PROPS = ROOT / "models" / "feeding.properties.yaml"
CONFIG = ROOT / "models" / "supervisor.yaml"


@pytest.fixture(scope="module")
def feeding():
    net = load_net(NET)
    return net, load_properties(PROPS, net)


def _mutant_config(tmp_path, place, seconds):
    text = CONFIG.read_text()
    old = next(ln for ln in text.splitlines() if ln.strip().startswith(f"{place}: {{seconds:"))
    new = old.replace(old.split("seconds:")[1].split(",")[0], f" {seconds}")
    path = tmp_path / "supervisor.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_the_worst_cases_are_the_configured_timeouts_plus_one_period(feeding):
    net, props = feeding
    rows, summary = check_timed(net, props, str(CONFIG))
    cfg = load_config(CONFIG)
    p, to = time_value(cfg.period_s), {k: time_value(v.seconds) for k, v in cfg.timeouts.items()}
    to["X1"] = time_value(net.place("X1").timeout.seconds)
    worst = {r["id"]: Fraction(r["timed"]["worst_case"]) for r in rows}
    assert all(r["holds"] for r in rows)
    assert worst["T1"] == p                                  # a stop: the next control step
    assert worst["T2"] == to["X5"] + p and worst["T3"] == to["X6"] + p
    assert worst["T5"] == to["X7"] + p
    assert worst["T4"] == sum(to[x] + p for x in ("X2", "X3", "X4", "X5", "X6", "X7"))
    assert worst["T6"] == to["X1"] + p
    assert summary["period_s"] == cfg.period_s and len(summary["timeouts"]) == 8


def test_a_mutant_timeout_is_caught_with_a_timed_trace_that_replays(feeding, tmp_path):
    net, props = feeding
    cfg_path = _mutant_config(tmp_path, "X5", 40.0)
    rows = {r["id"]: r for r in check_timed(net, props, str(cfg_path))[0]}
    t2 = rows["T2"]
    assert not t2["holds"] and t2["kind"] == "timed counterexample"
    assert t2["trace"][-1] == "u4_X4_X5" and len(t2["times"]) == len(t2["trace"])
    tt = t2["timed"]
    assert tt["end_s"] - tt["wait_from_s"] == pytest.approx(40.02)
    tpn, _ = timed_model(net, load_config(cfg_path))
    ms = replay_timed(tpn, [(s["transition"], s["time"]) for s in tt["trace"]],
                      until=Fraction(tt["end_s"]).limit_denominator(1000))
    assert tpn.marking_dict(ms[-1]) == {"X5": 1}
    assert rows["T3"]["holds"] and rows["T1"]["holds"]


def test_a_slower_stop_handling_is_caught(feeding, tmp_path):
    net, props = feeding
    text = CONFIG.read_text().replace("period_s: 0.02", "period_s: 0.2")
    (tmp_path / "s.yaml").write_text(text)
    rows = {r["id"]: r for r in check_timed(net, props, str(tmp_path / "s.yaml"))[0]}
    assert not rows["T1"]["holds"]
    assert rows["T1"]["trace"][-1] == "press:u8"             # the wait starts at the press


def test_cli_reports_the_worst_cases_and_a_mutant_exits_1(tmp_path, capsys):
    cfg_path = _mutant_config(tmp_path, "X6", 45.0)
    assert main(["verify", str(NET), "--config", str(cfg_path), "--out", str(tmp_path / "r")]) == 1
    out = capsys.readouterr().out
    assert "T3   FAILS" in out and "timed counterexample: u1_X0_X1@" in out
    assert "until 45.02 s" in out
    md = (tmp_path / "r" / "report.md").read_text()
    assert "## Timed properties: worst-case bounds" in md and "| X6 | 45 | u6 |" in md
    assert "Timed properties: worst-case bounds" in (tmp_path / "r" / "report.html").read_text()


@pytest.mark.parametrize("formula, message", [
    ("AG (X5 -> AF[2,30] X6)", "lower bound of 0"),
    ("AG (X5 -> AF[0,30] X66)", "unknown place or signal 'X66'"),
])
def test_a_malformed_timed_property_is_refused_at_load(tmp_path, formula, message):
    p = tmp_path / "p.yaml"
    p.write_text(f"format: robobk-properties/1\nproperties:\n  - id: T\n    text: t\n"
                 f"    formula: {formula}\n")
    with pytest.raises(NetFileError, match=message) as e:
        load_properties(p, load_net(NET))
    assert "line 5" in str(e.value) and "a timed formula" in str(e.value)


def test_a_missing_timing_configuration_is_refused(tmp_path):
    p = tmp_path / "p.yaml"
    p.write_text("format: robobk-properties/1\nproperties:\n  - id: T\n    text: t\n"
                 "    formula: AG (X6 -> AF[0,30] !X6)\ntiming:\n  config: none.yaml\n")
    props = load_properties(p, load_net(NET))            # read when a timed property is checked
    with pytest.raises(NetFileError, match="line 7: expected an existing supervisor configuration"):
        check_timed(load_net(NET), props, timing_source(props))


def _meal(path, config_path, stop_at=None):
    """A logged meal on the ideal plant: one bite, the person never takes it (the X6
    timeout retracts), then the meal ends; with ``stop_at`` a stop pressed in X6."""
    net = load_net(NET)
    plant = IdealPlant(step_s=0.02)
    sup = Supervisor(net, plant, {p.action: Action for p in net.places},
                     config=load_config(config_path), log=JsonlLog(path))
    for sig in ("u1", "food_located", "u2", "u3", "u4", "u5"):
        sup.post(sig, source="test")
        sup.process()
        sup.step()
    t6 = sup.now()
    while sup.place == "X6" and sup.now() < 100:
        if stop_at is not None and sup.now() - t6 >= stop_at:
            plant.inject("estop_pressed")
            stop_at = None
        sup.step()
    sup.post("u10", source="test")
    sup.process()
    sup.close()


def test_replay_timed_passes_a_meal_within_the_bounds_and_flags_one_beyond(tmp_path, capsys):
    _meal(tmp_path / "ok.jsonl", CONFIG)
    assert main(["replay", str(tmp_path / "ok.jsonl"), "--timed", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    rows = {r["id"]: r for r in res["properties"]}
    assert res["ok"] and rows["T3"]["observed_worst_s"] == pytest.approx(30.0, abs=0.03)
    _meal(tmp_path / "slow.jsonl", _mutant_config(tmp_path, "X6", 40.0))
    assert main(["replay", str(tmp_path / "slow.jsonl"), "--timed"]) == 1
    err = capsys.readouterr().err
    assert "T3: BOUND EXCEEDED: waited 40" in err and "a defect of the model or of the plant" in err


def test_replay_timed_measures_a_stop_from_the_plants_report(tmp_path, capsys):
    _meal(tmp_path / "stop.jsonl", CONFIG, stop_at=5.0)
    assert main(["replay", str(tmp_path / "stop.jsonl"), "--timed", "--json"]) == 0
    rows = {r["id"]: r for r in json.loads(capsys.readouterr().out)["properties"]}
    assert 0 <= rows["T1"]["observed_worst_s"] <= 0.02
    from robobk.supervisor import read_log
    from robobk.timedlog import positions

    pos = positions(read_log(tmp_path / "stop.jsonl"), {"u8"})
    assert any("u8" in pend for _, _, pend in pos)             # the press was seen pending


def test_a_campaign_scenario_reports_a_wait_beyond_a_bound_as_a_violation(tmp_path):
    """The campaign's check (robobk.campaign.runner._timed_violations) reads the timed bounds
    beside the scenario's net: a bound the logged meal exceeds is a violation named by it."""
    import shutil

    from robobk.campaign.runner import _timed_violations
    from robobk.meal import plan_meal
    from robobk.supervisor import read_log

    net_file = tmp_path / "feeding.net.yaml"
    shutil.copy(NET, net_file)
    (tmp_path / "feeding.properties.yaml").write_text(
        "format: robobk-properties/1\nproperties:\n"
        "  - {id: T9, text: the spoon leaves the face within 10 s, "
        "formula: 'AG (X6 -> AF[0,10] !X6)'}\n"
        "  - {id: T8, text: the approach ends in 31 s, formula: 'AG (X5 -> AF[0,31] !X5)'}\n")
    _meal(tmp_path / "m.jsonl", CONFIG)                 # the X6 timeout: 30 s at the face
    plan = plan_meal(1, net_path=net_file)
    found = _timed_violations(plan, read_log(tmp_path / "m.jsonl"))
    assert [v["check"] for v in found] == ["T9"]
    assert "beyond the verified bound of 10 s: a defect of the model or of the plant" in \
        found[0]["message"]
    assert _timed_violations(plan_meal(1), read_log(tmp_path / "m.jsonl")) == []   # T1-T6


def test_replay_timed_with_a_malformed_property_file_is_bad_input(tmp_path, capsys):
    _meal(tmp_path / "m.jsonl", CONFIG)
    bad = tmp_path / "p.yaml"
    bad.write_text("format: robobk-properties/1\nproperties:\n"
                   "  - {id: T, text: t, formula: 'AG (X6 -> AF[0,x] !X6)'}\n")
    assert main(["replay", str(tmp_path / "m.jsonl"), "--timed", "--properties", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "p.yaml, line 3: expected a timed formula" in err and "Traceback" not in err
