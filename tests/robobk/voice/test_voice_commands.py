"""Voice commands through the net: a phrase posts its control's signal with source
``user:voice``; voice never leaves the latched stop (X8), whatever is said there."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import tempfile
import wave
from pathlib import Path

import numpy as np
import pytest

from robobk.errors import DataFileError
from robobk.panel.assembly import assemble
from robobk.panel.config import load_panel_config
from robobk.panel.session import PanelSession
from robobk.voice.commands import VoiceCommands
from robobk.voice.config import VoiceCommand, load_voice_config
from robobk.voice.corpus import RATE, require_tools, synth
from robobk.voice.spotter import Heard, Spotter, wav_chunks

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture
def session(tmp_path):
    s = PanelSession(assemble(plant="ideal", bites=1, log_path=tmp_path / "log.jsonl"),
                     time_scale=50.0)
    s.start()
    yield s
    s.shutdown()


def _records(session):
    import json
    session.sup.log.flush() if hasattr(session.sup.log, "flush") else None
    return [json.loads(x) for x in Path(session.asm.log_path).read_text().splitlines()]


def _said(phrases, path):
    """``phrases`` spoken by espeak-ng (en-us), 1.5 s apart, into a 16 kHz WAV."""
    require_tools()
    with tempfile.TemporaryDirectory() as d:
        parts = [np.zeros(RATE // 2)]
        for p in phrases:
            parts += [synth(p, "en-us", 150, 50, Path(d)), np.zeros(int(1.5 * RATE))]
    x = np.concatenate(parts) + np.random.default_rng(0).normal(0, 20, sum(map(len, parts)))
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1), w.setsampwidth(2), w.setframerate(RATE)
        w.writeframes(np.clip(x, -32767, 32767).astype(np.int16).tobytes())
    return path


#: thresholds that hear espeak-ng's clear en-us voice (the shipped ones are stricter for the
#: phrases that move the arm): the test is that nothing heard leaves X8
KEEN = {"stop": -20, "pause": -30, "resume": -45, "next bite": -55}


def test_in_the_latched_stop_no_phrase_said_leaves_it(session, tmp_path):
    shipped = load_voice_config(panel=session.config)
    cfg = dataclasses.replace(shipped, commands=tuple(
        dataclasses.replace(c, threshold_log10=KEEN[c.phrase]) for c in shipped.commands))
    cmds = VoiceCommands(session, cfg)
    assert session.command("u1")["kind"] == "fire"
    heard = cmds.heard(Heard("stop", 0.0))            # "stop" is the emergency signal
    assert heard["kind"] == "fire" and session.sup.place == "X8", heard
    wav = _said(["resume", "next bite", "pause", "resume", "stop"], tmp_path / "x8.wav")
    for h in Spotter(cfg).run(wav_chunks(wav, cfg.chunk_s)):
        cmds.heard(h)
        assert session.sup.place == "X8"
    said = {a.get("phrase") or a.get("event", {}).get("data", {}).get("phrase")
            for a in cmds.answers[1:]}
    assert "resume" in said and len(cmds.answers) >= 3, cmds.answers   # heard, and refused
    assert session.sup.place == "X8"
    recs = [r for r in _records(session) if r.get("source") == "user:voice"
            or (r.get("event") or {}).get("source") == "user:voice"]
    assert recs and all((r.get("event") or {}).get("signal") != "u9" for r in recs)


def test_a_caregiver_control_is_never_pressed_by_voice_even_if_a_file_asked(session):
    cfg = load_voice_config(panel=session.config)
    rogue = dataclasses.replace(cfg, commands=(*cfg.commands,
                                               VoiceCommand("release", "release", -10)))
    cmds = VoiceCommands(session, rogue)      # past the file's check (it refuses this)
    assert session.command("u1")["kind"] == "fire"
    assert cmds.heard(Heard("stop", 0.0))["kind"] == "fire"
    out = cmds.heard(Heard("release", 1.0))
    assert out["kind"] == "refused" and "caregiver" in out["reason"], out
    assert session.sup.place == "X8"


def test_pause_by_voice_is_the_pause_buttons_signal_with_its_own_source(session):
    cmds = VoiceCommands(session, load_voice_config(panel=session.config))
    assert session.command("u1")["kind"] == "fire"
    rec = cmds.heard(Heard("pause", 0.0))
    assert rec["kind"] == "fire" and rec["event"]["signal"] == "u10", rec
    assert rec["event"]["source"] == "user:voice" and session.sup.place == "X9"


@pytest.mark.parametrize("edit, expected", [
    pytest.param("  - {phrase: release, control: release, threshold_log10: -20}\n",
                 "voice never releases", id="a caregiver's control"),
    pytest.param("  - {phrase: stop, control: pause, threshold_log10: -20}\n",
                 "a phrase given once", id="a phrase twice"),
    pytest.param("  - {phrase: halt, control: nothing, threshold_log10: -20}\n",
                 "a control of the panel", id="no such control"),
    pytest.param("  - {phrase: halt, control: stop, threshold_log10: -90}\n",
                 "threshold_log10", id="a threshold out of range"),
    pytest.param("  - {phrase: xyzzyq, control: stop, threshold_log10: -20}\n",
                 "dictionary", id="a word not in the dictionary"),
])
def test_a_voice_file_that_breaks_a_rule_is_refused_naming_expected_and_found(tmp_path, edit,
                                                                            expected):
    path = tmp_path / "voice.yaml"
    path.write_text((ROOT / "models" / "voice.yaml").read_text() + edit)
    panel = load_panel_config()
    spotter = Spotter(load_voice_config())
    with pytest.raises(DataFileError) as exc:
        load_voice_config(path, panel=panel, dictionary=spotter.knows)
    assert expected in str(exc.value) and "voice.yaml" in str(exc.value)


def test_serve_refuses_audio_it_cannot_hear_with_exit_2_and_nothing_moves(tmp_path):
    wav = tmp_path / "phone.wav"
    with wave.open(str(wav), "wb") as w:
        w.setnchannels(2), w.setsampwidth(2), w.setframerate(8000)
        w.writeframes(bytes(8000))
    r = subprocess.run([sys.executable, "-m", "robobk.cli", "serve", "--plant", "ideal",
                        "--http-port", "0", "--voice", str(wav), "--out", str(tmp_path / "o")],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "expected WAV at 16000 Hz, 1 channel, 16 bits, found 8000 Hz, 2 channels" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "o" / "log.jsonl").exists()
