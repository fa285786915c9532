"""The keyword spotter and the audio it listens to.

:class:`Spotter` runs pocketsphinx's keyword search (``kws``) over 16-bit mono PCM at the
model's 16 kHz, with one threshold per phrase (``models/voice.yaml``); each phrase heard is
a :class:`Heard` stamped with the audio time at the end of the chunk in which it was
recognised (the chunk is ``chunk_s`` long), so a latency measured on a recording is the
one a live microphone would see, less the decoder's compute time.

Audio sources (:func:`wav_chunks`): a WAV file, or a WAV stream on standard input
(``-``). The live source is a recorder writing WAV to a pipe, e.g. ALSA's::

    arecord -q -f S16_LE -r 16000 -c 1 -t wav | robobk serve --voice -

(any recorder that writes 16 kHz mono 16-bit WAV to its standard output will do).  A WAV of
another rate, width or channel count is refused with the expected format named.

Examples
--------
>>> from robobk.voice.config import load_voice_config
>>> s = Spotter(load_voice_config())
>>> s.knows("stop"), s.knows("xyzzy")
(True, False)
>>> s.feed(bytes(3200), 0.1)
[]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
import wave
from dataclasses import dataclass

from ..errors import RobobkError

__all__ = ["Spotter", "Heard", "wav_chunks", "open_wav"]


@dataclass(frozen=True)
class Heard:
    phrase: str
    t: float            # s of audio read when it was recognised


class Spotter:
    """pocketsphinx's keyword spotting for the phrases of ``cfg`` (a VoiceConfig)."""

    def __init__(self, cfg):
        from pocketsphinx import Decoder

        self.cfg = cfg
        fd, path = tempfile.mkstemp(suffix=".kws", prefix="robobk-voice-")
        try:
            with os.fdopen(fd, "w", encoding="ascii") as fh:
                for c in cfg.commands:
                    fh.write(f"{' '.join(c.phrase.split())} /1e{c.threshold_log10:+g}/\n")
            self._dec = Decoder(kws=path, logfn=os.devnull, kws_plp=10.0 ** cfg.phone_loop_log10)
        finally:
            os.unlink(path)
        self._started = False
        self._seen = 0
        self._last: dict[str, float] = {}
        self._phrases = [' '.join(c.phrase.split()) for c in cfg.commands]

    def knows(self, word: str) -> bool:
        """Whether ``word`` is in the model's dictionary."""
        return self._dec.lookup_word(word) is not None

    def reset(self) -> None:
        if self._started:
            self._dec.end_utt()
            self._started = False
        self._seen = 0

    def feed(self, pcm: bytes, t: float) -> list[Heard]:
        """Give the spotter ``pcm`` (16-bit mono at 16 kHz) ending at audio time ``t``."""
        if not self._started:
            self._dec.start_utt()
            self._started = True
        self._dec.process_raw(pcm, False, False)
        segs = list(self._dec.seg() or ()) if self._dec.hyp() is not None else []
        if len(segs) <= self._seen:
            return []
        said = f" {' '.join(' '.join(g.word.split()) for g in segs[self._seen:])} "
        self._seen = len(segs)
        if self._seen > 1000:         # a long listen: start a fresh search now and then
            self.reset()
        out = []
        for phrase in self._phrases:           # the file's order: stop first
            if f" {phrase} " not in said:
                continue
            last = self._last.get(phrase)
            self._last[phrase] = t
            if last is None or t - last >= self.cfg.repeat_s:
                out.append(Heard(phrase, t))   # (said again at once: one command)
        return out

    def run(self, chunks):
        """Every :class:`Heard` in ``chunks`` (``(pcm, t_end)`` pairs), in order."""
        for pcm, t in chunks:
            yield from self.feed(pcm, t)


def open_wav(src):
    """``src``: a path, ``-`` (standard input) or a binary stream; a checked ``wave`` reader."""
    name = "standard input" if src == "-" else str(getattr(src, "name", src))
    try:
        w = wave.open(sys.stdin.buffer if src == "-" else
                      (str(src) if isinstance(src, os.PathLike) else src), "rb")
    except (OSError, EOFError, wave.Error) as exc:
        raise RobobkError(f"--voice {name}: expected a WAV file or stream (16 kHz, mono, "
                          f"16-bit), found {exc}") from None
    found = (w.getframerate(), w.getnchannels(), w.getsampwidth() * 8)
    if found != (16000, 1, 16):
        w.close()
        raise RobobkError(f"--voice {name}: expected WAV at 16000 Hz, 1 channel, 16 bits, found "
                          f"{found[0]} Hz, {found[1]} channels, {found[2]} bits")
    return w


def wav_chunks(src, chunk_s: float = 0.1, pace: bool = False):
    """``(pcm, t_end)`` of ``src`` (see :func:`open_wav`), ``chunk_s`` at a time;
    ``pace``: no faster than real time (a recording played as if live)."""
    w = src if isinstance(src, wave.Wave_read) else open_wav(src)
    n = max(1, round(chunk_s * w.getframerate()))
    read, t0 = 0, time.monotonic()
    try:
        while True:
            pcm = w.readframes(n)
            if not pcm:
                return
            read += len(pcm) // 2
            t = read / w.getframerate()
            if pace and t > time.monotonic() - t0:
                time.sleep(t - (time.monotonic() - t0))
            yield pcm, t
    finally:
        w.close()
