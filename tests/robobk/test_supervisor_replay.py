"""``robobk replay``: the same events give the same firings, and a tampered log is caught."""

from __future__ import annotations

import json
import random
import shutil
from pathlib import Path

import pytest

from petri.io import load_net
from robobk.cli import main
from robobk.errors import DataFileError
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, JsonlLog, Supervisor, read_log
from robobk.supervisor.log import dump_log
from robobk.supervisor.replay import net_for_log, replay_events

NET_FILE = Path(__file__).resolve().parents[2] / "models" / "feeding.net.yaml"


def random_run(path, net_file=NET_FILE, seed=1, n=300):
    net = load_net(net_file)
    rng = random.Random(seed)
    plant = IdealPlant()
    sup = Supervisor(net, plant, {p.action: Action for p in net.places}, log=JsonlLog(path))
    labels = list(net.labels) + ["nonsense"]
    for _ in range(n):
        if rng.random() < 0.1:
            plant.inject(rng.choice(["stall", "pause_requested", "estop_released"]))
            sup.step(0.01)
        else:
            sup.post(rng.choice(labels), source="test")
            sup.process()
    sup.close()
    return sup


def write_chained(path, records):
    """A log file of ``records`` with a valid chain (as a holder of the log key would write it)."""
    dump_log(records, path)


def test_a_random_run_replays(tmp_path):
    sup = random_run(tmp_path / "log.jsonl")
    recs = read_log(tmp_path / "log.jsonl")
    res = replay_events(recs, net_for_log(recs))
    assert res.ok, res.describe()
    assert res.fired == len(sup.fired) > 20
    assert res.events == len(sup.fired) + len(sup.rejected)


def test_a_tampered_log_does_not_replay(tmp_path):
    random_run(tmp_path / "log.jsonl")
    lines = (tmp_path / "log.jsonl").read_text().splitlines()
    recs = [json.loads(x) for x in lines]
    i = next(k for k, r in enumerate(recs) if r["kind"] == "fire" and r["transition"] != "u8_X0_X8")
    recs[i]["transition"] = "u8_X0_X8"
    write_chained(tmp_path / "bad.jsonl", recs)          # even with a recomputed chain
    res = replay_events(read_log(tmp_path / "bad.jsonl"), load_net(NET_FILE))
    assert not res.ok and res.mismatches[0]["seq"] == recs[i]["seq"]
    assert main(["replay", str(tmp_path / "bad.jsonl")]) == 1
    assert main(["replay", str(tmp_path / "log.jsonl")]) == 0


def test_a_net_changed_since_the_run_is_refused(tmp_path, capsys):
    net_copy = tmp_path / "feeding.net.yaml"
    shutil.copy(NET_FILE, net_copy)
    random_run(tmp_path / "log.jsonl", net_file=net_copy)
    net_copy.write_text(net_copy.read_text().replace("seconds: 20.0", "seconds: 21.0"))
    with pytest.raises(DataFileError, match="the net changed since the run"):
        net_for_log(read_log(tmp_path / "log.jsonl"), str(tmp_path / "log.jsonl"))
    assert main(["replay", str(tmp_path / "log.jsonl")]) == 2
    assert "the net changed since the run" in capsys.readouterr().err


def test_replay_of_a_missing_or_broken_log_is_bad_input(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "none.jsonl")]) == 2
    (tmp_path / "x.jsonl").write_text("not json\n")
    assert main(["replay", str(tmp_path / "x.jsonl")]) == 2
    err = capsys.readouterr().err
    assert "no such file" in err and "x.jsonl, line 1" in err


def test_only_a_simulated_meal_can_be_rerun(tmp_path, capsys):
    random_run(tmp_path / "log.jsonl")
    assert main(["replay", str(tmp_path / "log.jsonl"), "--rerun"]) == 2
    assert "only a simulated meal can be re-run" in capsys.readouterr().err


@pytest.mark.parametrize("records, what", [
    ([{"kind": "fire"}], "line 2: expected a 'fire' record with 'event'"),
    ([{"kind": "reject", "event": {"signal": 5}, "reason": "x"}], "line 2: expected a 'reject' record with 'event.signal'"),
    ([{"kind": "forced", "marking_before": {"X99": 3}}], "a marking over the places of net"),
])
def test_a_log_with_broken_records_is_bad_input_not_a_traceback(tmp_path, capsys, records, what):
    import hashlib
    start = {"kind": "start", "t": 0.0, "net_file": str(NET_FILE),
             "net_sha256": hashlib.sha256(NET_FILE.read_bytes()).hexdigest()}
    write_chained(tmp_path / "k.jsonl", [start] + records)
    assert main(["replay", str(tmp_path / "k.jsonl")]) == 2
    assert what in capsys.readouterr().err
    start["meta"] = {"runner": "robobk simulate"}
    write_chained(tmp_path / "m.jsonl", [start])
    assert main(["replay", str(tmp_path / "m.jsonl"), "--rerun"]) == 2
    assert "the number of bites" in capsys.readouterr().err
    assert main(["replay", str(tmp_path)]) == 2
    assert "expected a log file, found a directory" in capsys.readouterr().err


def test_several_logs_replay_one_after_the_other(tmp_path, capsys):
    """``robobk replay runs/simulate-*/log.jsonl`` with two runs there: each is reported
    under its name, and the worst status wins."""
    for name, seed in (("a", 1), ("b", 2)):
        (tmp_path / name).mkdir()
        random_run(tmp_path / name / "log.jsonl", seed=seed, n=60)
    good = [str(tmp_path / n / "log.jsonl") for n in ("a", "b")]
    assert main(["replay", *good]) == 0
    out = capsys.readouterr().out
    assert out.count("== ") == 2 and f"== {good[1]}" in out
    recs = [json.loads(x) for x in (tmp_path / "b" / "log.jsonl").read_text().splitlines()]
    i = next(k for k, r in enumerate(recs) if r["kind"] == "fire" and r["transition"] != "u8_X0_X8")
    recs[i]["transition"] = "u8_X0_X8"                       # the second log no longer replays
    write_chained(tmp_path / "b" / "log.jsonl", recs)
    assert main(["replay", *good]) == 1
    assert main(["replay", good[0]]) == 0
