"""The supervisor's log is a hash chain: replay names the first record altered, removed,
reordered or appended, and whether the log ended cleanly (hostile-input item 10)."""

from __future__ import annotations

import hashlib
import json
import random

import pytest

from pathlib import Path

from petri.io import load_net
from robobk.cli import main
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, JsonlLog, Supervisor
from robobk.supervisor import logkey
from robobk.supervisor.log import GENESIS, dump_log, read_log, seal, verify_chain

NET_FILE = Path(__file__).resolve().parents[2] / "models" / "feeding.net.yaml"


def random_run(path, n):
    net = load_net(NET_FILE)
    rng = random.Random(3)
    plant = IdealPlant()
    sup = Supervisor(net, plant, {p.action: Action for p in net.places}, log=JsonlLog(path))
    for _ in range(n):
        if rng.random() < 0.1:
            plant.inject(rng.choice(["stall", "pause_requested", "estop_released"]))
            sup.step(0.01)
        else:
            sup.post(rng.choice(list(net.labels)), source="test")
            sup.process()
    sup.close()


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    path = tmp_path_factory.mktemp("chain") / "log.jsonl"
    random_run(path, n=120)
    return path


def replay(capsys, path, *flags):
    code = main(["replay", str(path), *flags])
    return code, capsys.readouterr().err


def test_an_intact_log_replays_and_ended_cleanly(log, capsys):
    code = main(["replay", str(log)])
    assert code == 0 and "keyed chain intact" in capsys.readouterr().out
    check = verify_chain(log)
    assert check.ok and check.ended_cleanly and check.records == len(read_log(log))


def test_one_changed_byte_in_any_record_is_named(log, tmp_path, capsys):
    lines = log.read_bytes().split(b"\n")[:-1]
    rng = random.Random(7)
    for i, line in enumerate(lines, 1):
        pos = rng.randrange(len(line))
        new = bytes([rng.choice([b for b in range(256) if b != line[pos]])])
        bad = lines[:i - 1] + [line[:pos] + new + line[pos + 1:]] + lines[i:]
        p = tmp_path / "one-byte.jsonl"
        p.write_bytes(b"\n".join(bad) + b"\n")
        code, err = replay(capsys, p)
        assert code == 1, (i, pos, new, err)
        assert f"record {i}:" in err or (new == b"\n" and f"record {i + 1}" in err), (i, err)
        assert "Traceback" not in err


def test_a_removed_reordered_or_appended_record_is_named(log, tmp_path, capsys):
    lines = log.read_bytes().split(b"\n")[:-1]
    cases = {
        "removed": (lines[:9] + lines[10:], 10, "removed"),
        "reordered": (lines[:9] + [lines[10], lines[9]] + lines[11:], 10, "removed or moved"),
        "appended": (lines + [lines[5]], len(lines) + 1, ""),
        "first removed": (lines[1:], 1, "removed"),
    }
    for name, (bad, at, what) in cases.items():
        p = tmp_path / f"{name}.jsonl"
        p.write_bytes(b"\n".join(bad) + b"\n")
        code, err = replay(capsys, p)
        assert code == 1 and f"record {at}:" in err and what in err, (name, err)


def test_a_cut_log_is_not_a_clean_end(log, tmp_path, capsys):
    lines = log.read_bytes().split(b"\n")[:-1]
    p = tmp_path / "cut.jsonl"
    p.write_bytes(b"\n".join(lines[:-1]) + b"\n")            # the end record dropped
    code, err = replay(capsys, p)
    assert code == 1 and "did NOT end cleanly" in err
    p.write_bytes(b"\n".join(lines)[:-30])                    # cut inside the last record
    code, err = replay(capsys, p)
    assert code == 1 and f"record {len(lines)}:" in err


def _forged(log, tmp_path, **start_changes):
    """The log with its start record changed and the whole chain recomputed."""
    recs = read_log(log)
    recs[0].update(start_changes)
    for k in [k for k, v in start_changes.items() if v is None]:
        recs[0].pop(k)
    p = tmp_path / "forged.jsonl"
    dump_log(recs, p)
    return p


def test_a_log_without_the_nets_hash_is_refused(log, tmp_path, capsys):
    code, err = replay(capsys, _forged(log, tmp_path, net_sha256=None))
    assert code == 2 and "net_sha256" in err


def test_a_log_naming_a_private_file_as_its_net_does_not_quote_it(log, tmp_path, capsys):
    secret = tmp_path / "secret.txt"
    secret.write_text("root:x:0:0:SECRET-LINE:/root:/bin/bash\n")
    digest = hashlib.sha256(secret.read_bytes()).hexdigest()
    for sha in (digest, "0" * 64):
        code, err = replay(capsys, _forged(log, tmp_path, net_file=str(secret), net_sha256=sha))
        assert code == 2 and "SECRET-LINE" not in err and "Traceback" not in err


def test_rerun_checks_the_nets_hash(log, tmp_path, capsys):
    p = _forged(log, tmp_path, net_sha256="1" * 64,
                meta={"runner": "robobk simulate", "bites": 1, "net_file": str(NET_FILE)})
    code, err = replay(capsys, p, "--rerun")
    assert code == 2 and "the net changed since the run" in err


@pytest.mark.parametrize("payload", ["[" * 100000 + "]" * 100000, "1" * 5000, "-" + "9" * 30])
def test_hostile_json_in_a_record_is_bad_input(log, tmp_path, capsys, payload):
    recs = read_log(log)
    p = tmp_path / "deep.jsonl"
    dump_log(recs, p)
    lines = p.read_text().splitlines()
    body = json.dumps(recs[0], separators=(",", ":"))[:-1] + f',"x":{payload}}}'
    line, _ = seal(body, GENESIS, logkey.load_key())
    p.write_text(line + "\n")
    code, err = replay(capsys, p)
    assert code == 2 and "Traceback" not in err, err
