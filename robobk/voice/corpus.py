"""A spoken test corpus: commands synthesised with espeak-ng in several voices, speeds and
pitches, mixed by sox with pink noise and a babble of other talk (Debian: ``apt-get install
espeak-ng sox``, scripts/system-packages.txt).

:func:`command_stream` lays utterances of the phrases one after another, 2 to 3 s apart,
over the background, and returns the WAV and, for each utterance, the phrase and where its
voice starts and ends (the truth the score is measured against); :func:`background` is the
background alone (for false commands).  :func:`score` matches what a spotter heard against
the truth.  Everything is seeded: the same seed makes the same audio.
"""

from __future__ import annotations

import random
import shutil
import subprocess
import tempfile
import wave
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import RobobkError

__all__ = ["VOICES", "BABBLE", "Utterance", "synth", "command_stream", "background", "score",
           "require_tools"]

RATE = 16000
#: s of each babble talker's own talk; a longer background repeats it (each talker from
#: its own offset and with its own length, so the mixture does not repeat)
TALK_S = 90.0
#: espeak-ng voices (accent + variant): men, women, several accents of English
VOICES = ("en-us", "en-gb", "en-gb-scotland", "en-029", "en-gb-x-rp", "en-us+f3", "en-gb+f2",
          "en-us+m3", "en-gb-x-gbclan+f4", "en-us+m7", "en-gb-x-gbcwmd+f1", "en-029+m2")
#: the babble: talk at the table that is not a command
BABBLE = (
    "Would you like some more water with your lunch today?",
    "The weather is lovely this afternoon, we could sit outside later.",
    "My sister called this morning and said she will visit on Sunday.",
    "This soup tastes a little salty but the bread is very fresh.",
    "Did you watch the football match last night on television?",
    "I think the doctor comes around at three o'clock on Thursdays.",
    "Can you pass me the napkins and the small spoon from the drawer?",
    "The garden looks beautiful now that the roses are flowering.",
    "We should remember to buy milk, eggs and apples at the shop.",
    "He told me the train was late again because of the snow.",
    "Let us read the newspaper together after we finish eating.",
    "The nurse said your tablets are ready on the kitchen table.",
)


@dataclass(frozen=True)
class Utterance:
    phrase: str
    start: float      # s: the voice starts
    end: float        # s: the voice ends
    voice: str
    speed: int        # words per minute
    pitch: int        # 0..99


def require_tools() -> None:
    missing = [t for t in ("espeak-ng", "sox") if shutil.which(t) is None]
    if missing:
        raise RobobkError(f"the voice corpus needs {' and '.join(missing)}: expected them on "
                          f"PATH, found none (apt-get install {' '.join(missing)}; "
                          "scripts/system-packages.txt)")


def _run(argv) -> None:
    r = subprocess.run(argv, capture_output=True)
    if r.returncode != 0:
        raise RobobkError(f"{argv[0]} failed ({r.returncode}): {r.stderr.decode(errors='replace')[:200]}")


def _read(path) -> np.ndarray:
    with wave.open(str(path), "rb") as w:
        return np.frombuffer(w.readframes(w.getnframes()), np.int16).astype(np.float32)


def _write(path, x: np.ndarray) -> None:
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(RATE)
        w.writeframes(np.clip(x, -32767, 32767).astype(np.int16).tobytes())


def synth(text: str, voice: str, speed: int, pitch: int, tmp: Path) -> np.ndarray:
    """``text`` spoken by espeak-ng, resampled by sox to 16 kHz mono, peak at -3 dBFS."""
    raw, out = tmp / "say.wav", tmp / "say16.wav"
    _run(["espeak-ng", "-v", voice, "-s", str(speed), "-p", str(pitch), "-w", str(raw), text])
    _run(["sox", "-R", str(raw), "-r", str(RATE), "-c", "1", "-b", "16", str(out), "norm", "-3"])
    return _read(out)


def _voiced(x: np.ndarray) -> tuple[int, int]:
    loud = np.flatnonzero(np.abs(x) > 0.05 * np.abs(x).max())
    return int(loud[0]), int(loud[-1]) + 1


def _background(seconds: float, rng: random.Random, tmp: Path, noise_db: float,
                babble_db: float) -> Path:
    """Pink noise and three talkers of :data:`BABBLE`, mixed by sox (``noise_db`` and
    ``babble_db``: their levels against a -3 dBFS voice; ``None``: no babble)."""
    talkers = []
    total = int(seconds * RATE)
    for k in range(0 if babble_db is None else 3):
        parts, n = [], 0
        while n < min(seconds, TALK_S) * RATE:
            parts.append(synth(rng.choice(BABBLE), rng.choice(VOICES), rng.randint(140, 190),
                               rng.randint(20, 80), tmp))
            parts.append(np.zeros(rng.randint(RATE // 5, RATE)))
            n += len(parts[-2]) + len(parts[-1])
        talk = np.concatenate(parts)           # a longer background repeats it, talker by
        talk = np.resize(np.roll(talk, rng.randrange(len(talk))), total)   # talker, out of step
        talkers.append(tmp / f"talker{k}.wav")
        _write(talkers[-1], talk)
    noise, out = tmp / "noise.wav", tmp / "background.wav"
    _run(["sox", "-R", "-n", "-r", str(RATE), "-c", "1", "-b", "16", str(noise), "synth", f"{seconds}",
          "pinknoise", "norm", f"{noise_db - 3:.1f}"])
    if babble_db is None:
        return noise
    babble = tmp / "babble.wav"
    _run(["sox", "-R", "-m", *map(str, talkers), str(babble), "norm", f"{babble_db - 3:.1f}"])
    _run(["sox", "-R", "-m", "-v", "1", str(noise), "-v", "1", str(babble), str(out)])
    return out


def background(path, seconds: float, seed: int = 0, noise_db: float = -20.0,
               babble_db: float = -12.0) -> Path:
    """Write ``seconds`` of noise and babble (no command) to ``path``."""
    require_tools()
    with tempfile.TemporaryDirectory(prefix="robobk-voice-") as d:
        bg = _background(seconds, random.Random(seed), Path(d), noise_db, babble_db)
        shutil.copyfile(bg, path)
    return Path(path)


def command_stream(path, phrases, seed: int = 0, noise_db: float = -20.0,
                   babble_db: float = -12.0) -> list[Utterance]:
    """Write to ``path`` each of ``phrases`` spoken in turn (voice, speed 130..200 wpm,
    pitch 20..80 and level -3..-12 dBFS drawn from ``seed``) over noise and babble; the
    utterances, with where each one's voice starts and ends."""
    require_tools()
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory(prefix="robobk-voice-") as d:
        tmp = Path(d)
        track, truth, n = [np.zeros(RATE)], [], RATE
        for phrase in phrases:
            voice, speed, pitch = rng.choice(VOICES), rng.randint(130, 200), rng.randint(20, 80)
            x = synth(phrase, voice, speed, pitch, tmp) * 10 ** (-rng.uniform(0, 9) / 20)
            a, b = _voiced(x)
            truth.append(Utterance(phrase, (n + a) / RATE, (n + b) / RATE, voice, speed, pitch))
            gap = np.zeros(int(rng.uniform(2.0, 3.0) * RATE))
            track += [x, gap]
            n += len(x) + len(gap)
        speech = tmp / "speech.wav"
        _write(speech, np.concatenate(track))
        bg = _background(n / RATE, rng, tmp, noise_db, babble_db)
        _run(["sox", "-R", "-m", "-v", "1", str(speech), "-v", "1", str(bg), str(path)])
    return truth


def score(truth: list[Utterance], heard, within_s: float = 1.0) -> dict:
    """Match ``heard`` (:class:`~robobk.voice.spotter.Heard`) to ``truth``: an utterance is
    recognised when its phrase is heard between its start and ``within_s`` after its end;
    anything else heard is a false command.  Per phrase: utterances, recognised, latencies
    (s after the voice ends); and the false commands."""
    heard = list(heard)
    used = set()
    out: dict = {"phrases": {}, "false": []}
    for u in truth:
        p = out["phrases"].setdefault(u.phrase, {"said": 0, "recognised": 0, "latency_s": [],
                                                 "missed": []})
        p["said"] += 1
        hit = next((i for i, h in enumerate(heard) if i not in used and h.phrase == u.phrase
                    and u.start <= h.t <= u.end + within_s), None)
        if hit is None:
            p["missed"].append(u)
        else:
            used.add(hit)
            p["recognised"] += 1
            p["latency_s"].append(heard[hit].t - u.end)
    out["false"] = [h for i, h in enumerate(heard) if i not in used]
    return out
