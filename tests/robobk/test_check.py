"""``robobk check``: the summary, the JSON keys, exit codes, and the bad-file corpus."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from robobk.cli import main

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "data" / "bad"
BAD_FILES = sorted(p.name for p in BAD.iterdir() if p.is_file())


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def expectations(path: Path) -> list[str]:
    """The ``expect:`` line a corpus file carries: fragments separated by ``|``."""
    text = path.read_bytes().decode("utf-8", errors="replace")
    m = re.search(r"expect:(.*?)(?:-->|$)", text, re.M)
    assert m, f"{path.name} has no 'expect:' line"
    return [f.strip() for f in m.group(1).split("|") if f.strip()]


def test_corpus_is_not_empty():
    assert len(BAD_FILES) >= 30


@pytest.mark.parametrize("name", BAD_FILES)
def test_bad_file_is_refused_with_its_message(capsys, name):
    path = BAD / name
    code, out, err = run(capsys, "check", str(path))
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    message = err.strip()
    assert message.count("\n") == 0, "one paragraph, no traceback"
    assert str(path) in message, "the message names the file"
    for fragment in expectations(path):
        assert fragment in message


def test_bad_file_through_the_real_console_script():
    path = BAD / "unknown-place-in-arc.yaml"
    proc = subprocess.run([sys.executable, "-m", "robobk.cli", "check", str(path)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "unknown place 'b2'" in proc.stderr


def test_missing_file(capsys):
    code, _, err = run(capsys, "check", "no/such/net.yaml")
    assert code == 2 and "no such file" in err


def test_feeding_net_json(capsys):
    code, out, _ = run(capsys, "check", str(ROOT / "models" / "feeding.net.yaml"), "--json")
    assert code == 0
    d = json.loads(out)
    for key in ("places", "transitions", "states", "edges", "deadlocks", "bounded", "safe",
                "dead_transitions"):
        assert key in d
    assert d["places"] == 18            # X0-X10 and the memories from_X1..X6, from_X8
    assert d["states"] == 23
    assert d["deadlocks"] == []
    assert d["bounded"] is True and d["safe"] is True
    assert d["dead_transitions"] == []


def test_deadlocks_come_with_shortest_traces(capsys):
    net = ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000005" / "model.pnml"
    code, out, _ = run(capsys, "check", str(net), "--json")
    assert code == 1
    d = json.loads(out)
    assert len(d["deadlocks"]) == 2
    for dl in d["deadlocks"]:
        assert len(dl["trace"]) == 5  # every philosopher takes one fork: five steps, no fewer
        assert sorted(dl["marking"].values()) == [1] * 5


def test_por_finds_the_same_deadlocks_in_fewer_states_and_says_so(capsys):
    net = ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000010" / "model.pnml"
    _, out, _ = run(capsys, "check", str(net), "--json")
    full = json.loads(out)
    code, out, _ = run(capsys, "check", str(net), "--json", "--por")
    red = json.loads(out)
    assert code == 1
    assert red["reduction"]["method"] == "stubborn sets" and red["states"] < full["states"]
    assert sorted(map(str, (d["marking"] for d in red["deadlocks"]))) == \
        sorted(map(str, (d["marking"] for d in full["deadlocks"])))
    assert red["place_bounds"] is None and red["dead_transitions"] is None
    code, out, _ = run(capsys, "check", str(net), "--por")
    assert code == 1 and "stubborn-set reduced" in out and "not computed" in out


def test_text_summary_lists_deadlock_and_trace(capsys):
    net = ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000005" / "model.pnml"
    code, out, _ = run(capsys, "check", str(net))
    assert code == 1
    assert "deadlocks:          2" in out and "reached by:" in out


def test_max_states_stops_cleanly(capsys):
    net = ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000010" / "model.pnml"
    code, out, err = run(capsys, "check", str(net), "--max-states", "100")
    assert code == 3
    assert "limit of 100 states" in err and "Traceback" not in err


def test_unbounded_net_is_reported(capsys, tmp_path):
    f = tmp_path / "counter.yaml"
    f.write_text("format: robobk-net/1\nname: c\nplaces: [{name: clock}, {name: count}]\n"
                 "transitions: [{name: tick, inputs: [clock], outputs: [clock, count]}]\n"
                 "initial: {clock: 1}\n")
    code, out, _ = run(capsys, "check", str(f), "--json")
    assert code == 1
    d = json.loads(out)
    assert d["bounded"] is False and "count" in d["unbounded_places"]


def test_export_round_trip(capsys, tmp_path):
    src = ROOT / "models" / "feeding.net.yaml"
    for suffix in (".pnml", ".yaml", ".dot"):
        code, _, err = run(capsys, "export", str(src), str(tmp_path / f"f{suffix}"))
        assert code == 0, err
    code, out, _ = run(capsys, "check", str(tmp_path / "f.pnml"), "--json")
    assert code == 0 and json.loads(out)["states"] == 23
