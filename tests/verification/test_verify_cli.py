"""``robobk verify``: exit codes, report files and their keys, composition, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robobk.cli import main

ROOT = Path(__file__).resolve().parents[2]
FEED = str(ROOT / "models" / "feeding.net.yaml")


def test_feeding_net_verifies_and_writes_reports(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["verify", FEED, "--out", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["states"] == 23            # 11 states; X8 and X9 with each memory (from_X*)
    assert [p["id"] for p in rep["properties"]] == [f"P{i}" for i in range(1, 8)] + \
        [f"T{i}" for i in range(1, 7)]
    assert all(p["holds"] and isinstance(p["trace"], list) for p in rep["properties"])
    for p in rep["properties"]:
        assert set(p) >= {"id", "text", "holds", "trace"}
    assert rep["structural"]["p_invariants"] == [
        {f"X{i}": 1 for i in range(11)},
        # every place but X8 and X9, and the memories X8 or X9 always carries: one token
        {**{f"X{i}": 1 for i in range(11) if i not in (8, 9)},
         **{f"from_X{i}": 1 for i in (1, 2, 3, 4, 5, 6, 8)}}]
    html = (out / "report.html").read_text()
    assert "<svg" in html and "P7" in html and "http" not in html.split("<svg", 1)[0].lower()
    assert json.loads((out / "report.json").read_text())["states"] == 23
    assert "| P1 |" in (out / "report.md").read_text()


def test_pnml_export_checks_the_same(tmp_path, capsys):
    assert main(["verify", str(ROOT / "models" / "feeding.pnml"), "--properties",
                 str(ROOT / "models" / "feeding.properties.yaml"), "--out", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["all_hold"] is True


def test_failing_property_exits_1_with_trace(tmp_path, capsys):
    props = tmp_path / "p.yaml"
    props.write_text("format: robobk-properties/1\nproperties:\n"
                     "  - {id: Q1, text: never feed, formula: AG !X6}\n")
    assert main(["verify", FEED, "--properties", str(props), "--out", str(tmp_path / "r"),
                 "--json"]) == 1
    rep = json.loads(capsys.readouterr().out)
    q = rep["properties"][0]
    assert not q["holds"] and q["trace"][-1] == "u5_X5_X6" and len(q["trace"]) == 6
    assert len(q["markings"]) == 7 and q["markings"][-1] == {"X6": 1}
    assert "u5_X5_X6" in (tmp_path / "r" / "report.html").read_text()


def test_bad_property_file_exits_2_naming_the_line(tmp_path, capsys):
    props = tmp_path / "p.yaml"
    props.write_text("format: robobk-properties/1\nproperties:\n"
                     "  - id: Q1\n    text: t\n    formula: AG X42\n")
    assert main(["verify", FEED, "--properties", str(props), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "p.yaml, line 5" in err and "unknown place 'X42'" in err and "Traceback" not in err
    props.write_text("format: robobk-properties/1\nproperties:\n  - {id: Q1, txt: t, formula: X1}\n")
    assert main(["verify", FEED, "--properties", str(props), "--out", str(tmp_path / "r")]) == 2
    assert "unknown key 'txt'" in capsys.readouterr().err


def test_composed_model_with_spin(tmp_path, capsys):
    args = ["verify", FEED, "--compose", str(ROOT / "models" / "plant.net.yaml"),
            "--compose", str(ROOT / "models" / "faults.net.yaml"),
            "--properties", str(ROOT / "models" / "composed.properties.yaml"),
            "--portions", "10", "--out", str(tmp_path), "--json", "--cross-check", "spin"]
    assert main(args) == 0
    rep = json.loads(capsys.readouterr().out)
    assert [p["id"] for p in rep["properties"]][-2:] == ["P8", "P9"]
    assert rep["cross_check"]["agree"] and rep["states"] == rep["cross_check"]["their_states"]


def test_state_limit_exits_3(tmp_path):
    assert main(["verify", FEED, "--max-states", "5", "--out", str(tmp_path)]) == 3


def test_unbounded_net_fails_with_the_growing_place(tmp_path, capsys):
    (tmp_path / "counter.net.yaml").write_text(
        "format: robobk-net/1\nname: counter\nplaces: [{name: run}, {name: count}]\n"
        "transitions:\n- {name: tick, inputs: [run], outputs: [run, count]}\ninitial: {run: 1}\n")
    (tmp_path / "counter.properties.yaml").write_text(
        "format: robobk-properties/1\nproperties:\n"
        "  - {id: C1, text: bounded count, formula: AG (count <= 3)}\n")
    assert main(["verify", str(tmp_path / "counter.net.yaml"), "--out", str(tmp_path / "r"),
                 "--json"]) == 1
    rep = json.loads(capsys.readouterr().out)
    assert rep["bounded"] is False and rep["unbounded_places"] == ["count"]
    assert rep["properties"][0]["holds"] is False and rep["properties"][0]["trace"] == ["tick"]


@pytest.mark.parametrize("argv", [["verify-model"], ["verify", "model"]])
def test_verify_model_dispatches_to_the_arm_model_checks(tmp_path, capsys, argv):
    """The shipped arm model passes every check (exit 0); a failing check's exit 1 is
    tests/verification/test_model_verification.py::test_failing_check_gives_exit_1.
    ``robobk verify model`` is the old spelling: it still works and says it is deprecated."""
    code = main([*argv, "--out", str(tmp_path), "--json"])
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    deprecated = "deprecated, use robobk verify-model" in cap.err
    assert deprecated == (argv[0] == "verify")
    assert code == 0, [c for c in out["checks"] if not c["passed"]]
    ids = {c["id"] for c in out["checks"]}
    assert {"urdf.loads", "fk.drake_agreement", "collision.feeding"} <= ids
    assert all(c["passed"] for c in out["checks"])
    assert (tmp_path / "model-report.json").exists() and (tmp_path / "model-report.html").exists()
