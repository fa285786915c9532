"""The log's chain is keyed (HMAC-SHA256 with the installation's key, docs/supervisor-log.md):
an edit re-sealed without the key, a log sealed with another key or with none, a record after
the end record, an audit summary that lies about its violations, and a rerun whose violations
differ from the log's are each named, and none exits 0."""

from __future__ import annotations

import hashlib
import hmac
import json
import os
import random
import stat

import numpy as np
import pytest

from pathlib import Path

from petri.io import load_net
from robobk.audit import TrajectoryRecorder
from robobk.cli import main
from robobk.errors import DataFileError
from robobk.plants.ideal import IdealPlant
from robobk.safety import SafetyLimits, SafetyMonitor, Sample
from robobk.supervisor import Action, JsonlLog, MemoryLog, Supervisor, logkey
from robobk.supervisor.log import GENESIS, dump_log, read_log, seal

NET_FILE = Path(__file__).resolve().parents[2] / "models" / "feeding.net.yaml"


def small_run(path, n=40):
    net = load_net(NET_FILE)
    rng = random.Random(3)
    sup = Supervisor(net, IdealPlant(), {p.action: Action for p in net.places}, log=JsonlLog(path))
    for _ in range(n):
        sup.post(rng.choice(list(net.labels)), source="test")
        sup.process()
    sup.close()
    return path


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    return small_run(tmp_path_factory.mktemp("keyed") / "log.jsonl")


def replay(capsys, path, *flags):
    code = main(["replay", str(path), *flags])
    out = capsys.readouterr()
    return code, out.out + out.err


def lines_of(path):
    return path.read_bytes().split(b"\n")[:-1]


def reseal(lines, mac, genesis=GENESIS):
    """What a forger without the key can do: recompute every record's ``h`` with ``mac``."""
    prev, out = genesis, []
    for raw in lines:
        body = raw[:raw.rindex(b',"h":"')] + b"}"
        prev = mac(prev, body)
        out.append(body[:-1] + b',"h":"' + prev.encode() + b'"}')
    return b"\n".join(out) + b"\n"


def sha_chain(prev, body):
    return hashlib.sha256(prev.encode() + body).hexdigest()


def edited(lines):
    """The log with one firing's transition changed (the edit an intruder would make)."""
    i = next(i for i, raw in enumerate(lines)
             if b'"kind":"fire"' in raw and b'"transition":"u1_X0_X1"' not in raw)
    rec = json.loads(lines[i])
    out = list(lines)
    out[i] = lines[i].replace(f'"transition":"{rec["transition"]}"'.encode(),
                              b'"transition":"u1_X0_X1"')
    assert out[i] != lines[i]
    return out, i + 1


def test_the_key_is_made_on_first_use_owner_only_and_named_not_written(tmp_path, monkeypatch):
    path = tmp_path / "cfg" / "robobk" / "log.key"
    monkeypatch.setenv(logkey.ENV, str(path))
    assert logkey.load_key() is None and not path.exists()      # reading never creates one
    log = small_run(tmp_path / "log.jsonl", n=5)
    key = logkey.load_key()
    assert len(key) == 32 and path.read_text() == key.hex() + "\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert stat.S_IMODE(path.parent.stat().st_mode) == 0o700
    start = read_log(log)[0]
    assert start["format"] == "robobk-log/3" and start["key_id"] == logkey.key_id(key)
    assert key.hex().encode() not in log.read_bytes()
    small_run(tmp_path / "again.jsonl", n=5)
    assert logkey.load_key() == key                              # made once, then kept


def test_the_key_lives_outside_the_log_at_a_documented_place(monkeypatch, tmp_path):
    monkeypatch.delenv(logkey.ENV, raising=False)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "xdg"))
    assert logkey.key_path() == tmp_path / "xdg" / "robobk" / "log.key"
    monkeypatch.setenv("XDG_CONFIG_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert logkey.key_path() == tmp_path / "home" / ".config" / "robobk" / "log.key"
    monkeypatch.setenv(logkey.ENV, str(tmp_path / "mine.key"))
    assert logkey.key_path() == tmp_path / "mine.key"


def test_an_edit_resealed_without_the_key_is_named_by_replay_and_audit(log, tmp_path, capsys):
    lines = lines_of(log)
    bad, at = edited(lines)
    # an edit replay alone cannot see: the end record says the supervisor halted
    quiet = lines[:-1] + [lines[-1].replace(b'"halted":false', b'"halted":true')]
    assert quiet[-1] != lines[-1]
    stranger = os.urandom(32)
    forgeries = {
        "sha-256 chain, an edit replay cannot see": reseal(quiet, sha_chain),
        "sha-256 chain": reseal(bad, sha_chain),
        "hmac, a key of its own": reseal(
            bad, lambda p, b: hmac.new(stranger, p.encode() + b, hashlib.sha256).hexdigest()),
        "hmac, the key id as the key": reseal(
            bad, lambda p, b: hmac.new(logkey.key_id(logkey.load_key()).encode(), p.encode() + b,
                                       hashlib.sha256).hexdigest()),
    }
    for name, data in forgeries.items():
        p = tmp_path / "forged.jsonl"
        p.write_bytes(data)
        for flags in ((), ("--audit",), ("--json",)):
            code, text = replay(capsys, p, *flags)
            assert code == 1, (name, flags, text)
            assert "record 1:" in text or "\"record\": 1" in text, (name, text)
    # the same edit without re-sealing: the chain breaks at the edited record
    p = tmp_path / "edited.jsonl"
    p.write_bytes(b"\n".join(bad) + b"\n")
    code, text = replay(capsys, p)
    assert code == 1 and f"record {at}: altered" in text


def test_a_log_sealed_with_another_key_names_both_keys(log, tmp_path, capsys, monkeypatch):
    mine = logkey.key_id(logkey.load_key())
    other = tmp_path / "other.key"
    monkeypatch.setenv(logkey.ENV, str(other))
    theirs = logkey.key_id(logkey.load_key(create=True))
    code, text = replay(capsys, log)
    assert code == 1 and "record 1: sealed with another key" in text
    assert mine in text and theirs in text and str(other) in text
    code, text = replay(capsys, log, "--audit")
    assert code == 1 and "sealed with another key" in text


def test_without_a_key_a_keyed_log_cannot_be_checked_and_none_is_made(log, tmp_path, capsys,
                                                                     monkeypatch):
    missing = tmp_path / "none" / "log.key"
    monkeypatch.setenv(logkey.ENV, str(missing))
    code, text = replay(capsys, log)
    assert code == 2 and str(missing) in text and "no key file" in text
    assert read_log(log)[0]["key_id"] in text and "Traceback" not in text
    assert not missing.exists()


@pytest.mark.parametrize("content,mode,what", [
    ("ab" * 32 + "\n", 0o644, "mode 0644"),
    ("not a key\n", 0o600, "64 lowercase hex"),
    ("AB" * 32 + "\n", 0o600, "64 lowercase hex"),
])
def test_a_key_file_others_can_read_or_that_is_no_key_is_refused(log, tmp_path, capsys,
                                                                  monkeypatch, content, mode, what):
    p = tmp_path / "bad.key"
    p.write_text(content)
    p.chmod(mode)
    monkeypatch.setenv(logkey.ENV, str(p))
    code, text = replay(capsys, log)
    assert code == 2 and what in text and str(p) in text and "Traceback" not in text
    with pytest.raises(DataFileError, match=what):
        JsonlLog.check_path(tmp_path / "new.jsonl")              # runs check it before the port
    with pytest.raises(DataFileError, match=what):
        JsonlLog(tmp_path / "new.jsonl")                         # nor is a log written with it
    assert not (tmp_path / "new.jsonl").exists()


def test_an_unkeyed_log_is_read_but_never_authenticated(log, tmp_path, capsys):
    lines = [raw.replace(b'"format":"robobk-log/3"', b'"format":"robobk-log/2"') for raw in lines_of(log)]
    p = tmp_path / "old.jsonl"
    p.write_bytes(reseal(lines, sha_chain, hashlib.sha256(b"robobk-log/2").hexdigest()))
    code, text = replay(capsys, p)
    assert code == 1 and "UNAUTHENTICATED" in text and "replay ok" in text
    code, text = replay(capsys, p, "--json")
    r = json.loads(text)
    assert code == 1 and not r["ok"] and r["chain"]["authenticated"] is False


def _seal_after(lines, rec):
    """``rec`` sealed with the key after the last of ``lines`` (a key holder appends it)."""
    last = lines[-1]
    prev = last[last.rindex(b',"h":"') + 6:-2].decode()
    line, _ = seal(json.dumps(rec, separators=(",", ":")), prev, logkey.load_key())
    return lines + [line.encode()]


def test_a_record_sealed_after_the_end_record_is_named(log, tmp_path, capsys):
    lines = lines_of(log)
    end = json.loads(lines[-1])
    end.pop("h")
    for kind in ("end", "fire"):
        rec = dict(end, seq=end["seq"] + 1, kind=kind)
        if kind == "fire":
            rec.update(event={"signal": "u1", "source": "user"}, transition="u1_X0_X1")
        p = tmp_path / f"after-{kind}.jsonl"
        p.write_bytes(b"\n".join(_seal_after(lines, rec)) + b"\n")
        for flags in ((), ("--json",)):
            code, text = replay(capsys, p, *flags)
            assert code == 1, (kind, text)
            assert (f"record {len(lines) + 1}: appended after the end record" in text or
                    "appended after the end record" in json.loads(text)["problem"]), (kind, text)


# ------------------------------------------------------------------ the audit
def _meal_records(speed=0.2):
    """A tiny meal log: a start record, the monitor's set-up, samples (one near the face at
    ``speed``: a P12 breach above 0.05 m/s), its summary, and the end."""
    log = MemoryLog()
    log.write("start", 0.0, meta={"runner": "test"})
    mon = SafetyMonitor(SafetyLimits(), -np.ones(4), np.ones(4), np.ones(4))
    rec = TrajectoryRecorder(log, mon)
    mon.place = "X5"
    for i, (d, v) in enumerate([(0.3, 0.2), (0.08, speed), (0.07, speed), (0.3, 0.0)]):
        # the arm brings the spoon to ``d`` of the mouth (P12 judges the arm's own motion)
        mon.check(Sample(0.1 * i, np.zeros(4), np.zeros(4), True, np.array([0.3 - d, 0, 0]), v,
                         0.0, np.array([0.3, 0, 0]), np.zeros(4)))
    rec.finish(0.4)
    log.write("end", 0.4, marking={}, fired=0)
    return log.records


def _audit(capsys, records, tmp_path, name="meal.jsonl"):
    p = tmp_path / name
    dump_log(records, p)
    code = main(["replay", str(p), "--audit", "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_the_audit_confirms_a_failure_and_never_exits_0_for_it(tmp_path, capsys):
    code, r = _audit(capsys, _meal_records(), tmp_path)
    assert r["same_as_run"] and r["verdict"] == r["run_verdict"] == "fail: P12"
    assert code == 1 and not r["ok"]
    code, r = _audit(capsys, _meal_records(speed=0.01), tmp_path, "safe.jsonl")
    assert code == 0 and r["ok"] and r["verdict"] == "pass"


def test_the_audit_compares_the_violations_not_only_their_counts(tmp_path, capsys):
    recs = _meal_records()
    summary = next(r for r in recs if r["kind"] == "safety")["summary"]
    assert [v["property"] for v in summary["violations"]] == ["P12"]
    # the same property and counts, but the breach moved and its figures rewritten
    summary["violations"][0].update(t=0.3, message="spoon at 0.049 m/s (limit 0.05 m/s)")
    code, r = _audit(capsys, recs, tmp_path)
    assert code == 1 and not r["same_as_run"] and r["differences"] == ["violations"]
    # the violation removed (and its count): the verdict itself differs
    summary["violations"], summary["violation_counts"] = [], {}
    code, r = _audit(capsys, recs, tmp_path, "hidden.jsonl")
    assert code == 1 and r["run_verdict"] == "pass" and r["verdict"] == "fail: P12"
    assert r["differences"][:2] == ["verdict", "violations"]


# ------------------------------------------------------------------ the rerun's violations
def _with_campaign(records, violations):
    out = [dict(r) for r in records[:-1]]
    out.append({"seq": len(out) + 1, "kind": "campaign", "t": records[-1]["t"],
                "violations": violations})
    out.append(dict(records[-1], seq=len(out) + 1))
    return out


P12 = [{"check": "P12", "t": 1.5, "message": "spoon at 0.060 m/s"}]


@pytest.mark.parametrize("logged,again,code,says", [
    (P12, P12, 1, "rerun reproduces the failure"),
    (P12, [], 1, "rerun differs in its violations"),
    ([], P12, 1, "rerun differs in its violations"),
    (P12, [dict(P12[0], t=1.6)], 1, "rerun differs in its violations"),
    ([], [], 0, "rerun ok"),
])
def test_a_rerun_compares_the_violations_and_a_failure_never_exits_0(log, tmp_path, capsys,
                                                                     monkeypatch, logged, again,
                                                                     code, says):
    import robobk.commands.replay as rp

    recs = read_log(log)
    p = tmp_path / "campaign.jsonl"
    dump_log(_with_campaign(recs, logged), p)
    monkeypatch.setattr(rp, "rerun_meal", lambda records: _with_campaign(recs, again))
    got, text = replay(capsys, p, "--rerun")
    assert got == code and says in text, text
    got, text = replay(capsys, p, "--rerun", "--json")
    r = json.loads(text)
    assert r["same_violations"] is (says != "rerun differs in its violations")
    assert r["violations"] == logged and r["rerun_violations"] == again
