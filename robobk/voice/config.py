"""``models/voice.yaml``: the phrases the spotter listens for and what each one presses.

Schema (every key checked, ranges below):

=====================  ========================================================================
``sample_rate``        Hz of the audio read: the model's 16000 (a WAV at another rate is refused)
``chunk_s``            seconds of audio given to the spotter per step, 0.02..0.5
``repeat_s``           the same command heard again within this long is one command, 0..5 s
``phone_loop_log10``   the exponent of the phone loop's probability (pocketsphinx ``kws_plp``),
                       -6..0: the rival every phrase must beat (closer to 0: fewer false
                       commands, more missed ones)
``commands``           a list of ``{phrase, control, threshold_log10}``, 1..16 of them:
                       ``phrase`` words of the model's dictionary (1..4 words, unique);
                       ``control`` a control of ``models/panel.yaml``, never a caregiver's
                       (Release stop): voice never leaves the latched stop; ``threshold_log10``
                       the keyphrase threshold's exponent, -80..0
=====================  ========================================================================

Examples
--------
>>> cfg = load_voice_config()
>>> [c.phrase for c in cfg.commands]
['stop', 'pause', 'resume', 'next bite']
>>> cfg.command("stop").control
'stop'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import Field

from ..config.paths import MODELS_DIR
from ..config.schema import load_data_yaml, load_dataclass
from ..errors import DataFileError

__all__ = ["VoiceCommand", "VoiceConfig", "VOICE_FILE", "load_voice_config", "MODEL_RATE"]

VOICE_FILE = MODELS_DIR / "voice.yaml"
#: the sample rate of pocketsphinx's English acoustic model
MODEL_RATE = 16000


@dataclass(frozen=True)
class VoiceCommand:
    phrase: Annotated[str, Field(min_length=1, max_length=60)]
    control: Annotated[str, Field(min_length=1, max_length=40)]
    threshold_log10: Annotated[float, Field(ge=-80, le=0)] = -20.0


@dataclass(frozen=True)
class VoiceConfig:
    commands: Annotated[tuple[VoiceCommand, ...], Field(min_length=1, max_length=16)]
    sample_rate: Annotated[int, Field(ge=MODEL_RATE, le=MODEL_RATE)] = MODEL_RATE
    chunk_s: Annotated[float, Field(ge=0.02, le=0.5)] = 0.1
    repeat_s: Annotated[float, Field(ge=0, le=5)] = 1.5
    phone_loop_log10: Annotated[float, Field(ge=-6, le=0)] = -1.0

    def command(self, phrase: str) -> VoiceCommand:
        return next(c for c in self.commands if c.phrase == phrase)


def load_voice_config(path=None, panel=None, dictionary=None) -> VoiceConfig:
    """Load ``models/voice.yaml`` (or ``path``) and check it.

    ``panel``: the :class:`~robobk.panel.config.PanelConfig` the phrases press (every
    control must be one of its, never a caregiver's); ``dictionary``: a callable telling
    whether a word is in the spotter's dictionary (``None``: not checked here).

    Raises
    ------
    DataFileError
        Naming the file, the line, what was expected and what was found.
    """
    from ..panel.config import _where

    doc = load_data_yaml(path or VOICE_FILE)
    cfg = load_dataclass(VoiceConfig, doc)
    phrases = [" ".join(c.phrase.split()) for c in cfg.commands]
    for i, c in enumerate(cfg.commands):
        words = c.phrase.split()
        if not 1 <= len(words) <= 4 or not all(w.isalpha() and w.islower() for w in words):
            raise DataFileError(doc.file, _where(doc, ("commands", i, "phrase")),
                                "1 to 4 lower-case words", repr(c.phrase))
        if phrases.count(phrases[i]) > 1:
            raise DataFileError(doc.file, _where(doc, ("commands", i, "phrase")),
                                "a phrase given once", f"{c.phrase!r} twice")
        if dictionary is not None:
            unknown = [w for w in words if not dictionary(w)]
            if unknown:
                raise DataFileError(doc.file, _where(doc, ("commands", i, "phrase")),
                                    "words of the English model's dictionary",
                                    f"{', '.join(map(repr, unknown))} not in it")
        if panel is not None:
            ids = [k.id for k in panel.controls]
            if c.control not in ids:
                raise DataFileError(doc.file, _where(doc, ("commands", i, "control")),
                                    f"a control of the panel ({', '.join(ids)})", repr(c.control))
            if panel.control(c.control).caregiver:
                raise DataFileError(doc.file, _where(doc, ("commands", i, "control")),
                                    "a control the person may press (voice never releases a "
                                    "stop: a caregiver's control is never given a phrase)",
                                    f"{c.control!r}, a caregiver's control")
    return cfg
