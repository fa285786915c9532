"""The protocol has one source: the generated header and module must match it."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from petri.errors import NetFileError
from petri.yamlio import load_yaml_text
from robobk.hardware import protocol_gen as pg

ROOT = Path(__file__).resolve().parents[2]


def _gen():
    spec = importlib.util.spec_from_file_location("gen_protocol", ROOT / "scripts" / "gen_protocol.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generated_files_match_the_source():
    gen = _gen()
    for path, text in gen.outputs().items():
        assert path.read_text(encoding="utf-8") == text, (
            f"{path.relative_to(ROOT)} drifted from protocol/robobk-protocol.yaml: "
            "run scripts/gen_protocol.py")


def test_check_mode_detects_drift(tmp_path, monkeypatch):
    gen = _gen()
    hdr = tmp_path / "protocol_gen.h"
    hdr.write_text("/* stale */\n")
    monkeypatch.setattr(gen, "HEADER", hdr)
    monkeypatch.setattr(gen, "MODULE", tmp_path / "protocol_gen.py")
    monkeypatch.setattr(gen, "ROOT", tmp_path)
    assert gen.main(["--check"]) == 1
    assert gen.main([]) == 0
    assert gen.main(["--check"]) == 0


def test_header_and_module_agree_on_every_code():
    header = (ROOT / "firmware" / "robobk" / "src" / "protocol_gen.h").read_text()
    macros = {m[0]: m[1] for m in re.findall(r"#define (\w+)\s+(\S+)", header)}
    to_int = lambda s: int(s.rstrip("UL"), 0)  # noqa: E731
    for c in pg.Command:
        assert to_int(macros[f"RBK_CMD_{c.name}"]) == c
    for e in pg.Event:
        assert to_int(macros[f"RBK_EVT_{e.name}"]) == e
    for e in pg.Error:
        assert to_int(macros[f"RBK_ERR_{e.name}"]) == e
    for a in pg.Alarm:
        assert to_int(macros[f"RBK_ALARM_{a.name}"]) == a
    assert to_int(macros["RBK_WATCHDOG_MS"]) == pg.WATCHDOG_MS == 250
    assert to_int(macros["RBK_BAUD"]) == pg.BAUD


def _spec_text(**patch):
    text = (ROOT / "protocol" / "robobk-protocol.yaml").read_text()
    for old, new in patch.items():
        assert old in text
        text = text.replace(old, new)
    return text


@pytest.mark.parametrize("old,new,expect", [
    ("STOP:        {code: 0x05", "STOP:        {code: 0x04", "a unique code"),
    ("[[mask, u8]], reply: []}", "[[mask, u9]], reply: []}", "[name, type]"),
    ("default: [800, 800, 800, 380]", "default: [800, 800, 380]", "a list of 4 integers"),
])
def test_bad_source_names_the_line(old, new, expect):
    gen = _gen()
    doc = load_yaml_text(_spec_text(**{old: new}), "robobk-protocol.yaml")
    with pytest.raises(NetFileError) as e:
        gen.Spec(doc)
    msg = str(e.value)
    assert "robobk-protocol.yaml, line" in msg and expect in msg
