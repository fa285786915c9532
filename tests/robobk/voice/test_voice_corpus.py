"""The spotter on synthesised speech in noise and babble (espeak-ng and sox, seeded): the
CI's short corpus.  The issue's targets for "stop" are >= 95 % within 1 s and fewer than one
false command per hour; the shipped spotter misses them (docs/benchmarks.md, Voice: the
hour-long figures).  The bounds here are below the targets, a little under what it
measures, so that a spotter that stops hearing, or fires on everything, fails."""

from __future__ import annotations

import statistics

import pytest

from benchmarks.voice import CONDITION
from robobk.voice.config import load_voice_config
from robobk.voice.corpus import background, command_stream, score
from robobk.voice.spotter import Spotter, wav_chunks

MOVES = ("resume", "next bite")        # the phrases that move the arm


@pytest.fixture(scope="module")
def cfg():
    return load_voice_config()


def test_stop_is_heard_within_a_second_in_noise_and_babble(tmp_path, cfg):
    truth = command_stream(tmp_path / "stops.wav", ["stop"] * 20, seed=21, **CONDITION)
    assert len({(u.voice, u.speed, u.pitch) for u in truth}) >= 15      # many speakers
    sc = score(truth, Spotter(cfg).run(wav_chunks(tmp_path / "stops.wav", cfg.chunk_s)))
    stop = sc["phrases"]["stop"]
    rate = stop["recognised"] / stop["said"]
    assert rate >= 0.6, f"stop recognised in {rate:.0%} (target 95 %): missed {stop['missed']}"
    assert statistics.median(stop["latency_s"]) < 0.6
    moved = [h for h in sc["false"] if h.phrase in MOVES]
    assert not moved, moved


def test_a_minute_of_noise_and_babble_moves_nothing(tmp_path, cfg):
    bg = background(tmp_path / "bg.wav", 60.0, seed=22, **CONDITION)
    heard = list(Spotter(cfg).run(wav_chunks(bg, cfg.chunk_s)))
    moved = [h for h in heard if h.phrase in MOVES]
    # one minute bounds the rate at no better than "none in a minute": the hour is the benchmark's
    assert len(moved) <= 1, moved
    assert len(heard) <= 30, heard            # a spotter firing on everything fails
