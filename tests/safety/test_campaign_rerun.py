"""``robobk replay --rerun`` of a failing campaign scenario's log reproduces its failure: the
log records the scenario's violations (its ``campaign`` record), the rerun finds the same ones,
says so and exits 1; a log whose recorded violations the rerun does not find differs."""

from __future__ import annotations

import json

import pytest

from robobk.campaign.runner import CampaignSettings, run_scenario
from robobk.campaign.scenarios import Scenario
from robobk.cli import main
from robobk.supervisor.log import dump_log, read_log


@pytest.fixture(scope="module")
def failing(tmp_path_factory):
    from robobk.config.paths import SUPERVISOR_FILE

    tmp = tmp_path_factory.mktemp("rerun")
    strict = tmp / "strict.yaml"
    # P11 (the spoon kept level) judged from X1 on: the scoop in X2 tilts the spoon past 10
    # degrees, so the monitor reports a violation and the supervisor stops the meal (~10 s)
    text = SUPERVISOR_FILE.read_text()
    assert "level_places: [X4, X5, X6]" in text
    strict.write_text(text.replace("level_places: [X4, X5, X6]",
                                   "level_places: [X1, X2, X3, X4, X5, X6]"))
    log = tmp / "scenario.jsonl"
    res = run_scenario(Scenario(1, 2, "cooperative", (0.0, 0.0, 0.0), 0.0, ()),
                       CampaignSettings(supervisor_file=strict), log_path=log)
    return res, log


def test_the_log_of_a_failing_scenario_records_its_violations(failing):
    res, log = failing
    assert [v["check"] for v in res["violations"]] == ["P11"], res["violations"]
    rec = [r for r in read_log(log) if r["kind"] == "campaign"]
    assert len(rec) == 1 and rec[0]["violations"] == res["violations"]


def test_a_rerun_of_a_failing_campaign_log_reproduces_the_failure(failing, tmp_path, capsys):
    res, log = failing
    code = main(["replay", str(log), "--rerun", "--json"])
    r = json.loads(capsys.readouterr().out)
    assert code == 1 and not r["ok"] and r["same_violations"]
    assert r["rerun_violations"] == r["violations"] == res["violations"]
    assert r["firings"] == r["rerun_firings"] and "first_difference" not in r
    assert main(["replay", str(log), "--rerun"]) == 1
    err = capsys.readouterr().err
    assert "rerun reproduces the failure" in err and "P11 at t=" in err
    # the log, its violations taken out and re-sealed by a holder of the key: the rerun
    # still finds them, so the log differs from what the scenario does
    recs = read_log(log)
    next(r for r in recs if r["kind"] == "campaign")["violations"] = []
    hidden = tmp_path / "hidden.jsonl"
    dump_log(recs, hidden)
    code = main(["replay", str(hidden), "--rerun"])
    err = capsys.readouterr().err
    assert code == 1 and "rerun differs in its violations" in err, err
    assert "the log records none" in err
