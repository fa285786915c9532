"""A phrase heard → the panel control's signal in the current place, through the net.

:class:`VoiceCommands` is the voice's bridge to a :class:`~robobk.panel.session.PanelSession`:
each :class:`~robobk.voice.spotter.Heard` phrase names a control (``models/voice.yaml``);
the signal that control posts in the current place (``models/panel.yaml`` ``offers``) is
posted with source ``user:voice``, like that button, and the net decides.  "stop" is the
Stop control: the emergency signal (u8) wherever the net enables it.

Voice never leaves the latched stop: a caregiver's control (Release stop) is refused here
as well as by the file's check (the panel file makes every control that leaves the stop a
caregiver's); in the stop place no other control offers a signal.  A phrase its control does not offer in the current place is a
``panel`` record (``what: refused``, ``source: user:voice``), and nothing is posted.

:func:`listen` runs a spotter over an audio source in a thread of its own
(``robobk serve --voice SRC``).
"""

from __future__ import annotations

import threading

__all__ = ["VoiceCommands", "listen", "SOURCE"]

SOURCE = "user:voice"


class VoiceCommands:
    """``session``'s controls pressed by phrases of ``voice`` (a VoiceConfig)."""

    def __init__(self, session, voice):
        self.session = session
        self.panel = session.config
        self.by_phrase = {" ".join(c.phrase.split()): c for c in voice.commands}
        self.answers: list[dict] = []

    def signal_for(self, phrase: str, place: str) -> tuple[str | None, str | None]:
        """(signal, None) that ``phrase`` posts in ``place``, or (None, the reason it is not)."""
        cmd = self.by_phrase.get(phrase)
        if cmd is None:
            return None, f"{phrase!r} is not a voice command"
        control = self.panel.control(cmd.control)
        if control.caregiver:
            return None, f"{control.name} is the caregiver's alone (never by voice)"
        sig = control.signal_in(place)
        if sig is None:
            return None, f"{control.name} is not offered in {place}"
        return sig, None

    def heard(self, h) -> dict:
        """Post what ``h`` (a Heard) presses; the supervisor's record, or the refusal."""
        place = self.session.sup.place
        sig, reason = self.signal_for(h.phrase, place)
        data = {"phrase": h.phrase, "audio_s": round(h.t, 2)}
        if sig is None:
            self.session.note("refused", signal=h.phrase, source=SOURCE, reason=reason, **data)
            rec = {"kind": "refused", "reason": reason, "phrase": h.phrase}
        else:
            rec = self.session.command(sig, SOURCE, data)
        self.answers.append(rec)
        return rec


def listen(spotter, chunks, commands: VoiceCommands, on_error=None) -> threading.Thread:
    """A daemon thread posting every phrase ``spotter`` hears in ``chunks``."""

    def run():
        try:
            for h in spotter.run(chunks):
                commands.heard(h)
        except Exception as exc:          # a broken stream ends the voice, never the meal
            if on_error is not None:
                on_error(exc)

    t = threading.Thread(target=run, name="robobk-voice", daemon=True)
    t.start()
    return t
