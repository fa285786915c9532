"""Who controls the arm: one client at a time, the others view only; and the heartbeat rule.

A client is named by the id its page chose (or ``"api"``).  The first client to claim
the seat holds it; another may take it only once the holder has been silent (no
heartbeat) longer than ``takeover_s`` or released it (:meth:`ControlSeat.current` is then
``None``, and a page that sees nobody in control claims the seat).  Heartbeats are kept on the wall
clock (they measure the client's link, not the plant).

A client's silence is counted only up to the moment the server has read everything that
reached it (:meth:`ControlSeat.heard`, stamped by the web server's own event loop): a
server starved of the CPU for a while leaves heartbeats unread in its socket, and that
delay is the server's, not the client's.  Without a stamp the silence runs to now.

Examples
--------
>>> seat = ControlSeat(clock=iter([0.0, 0.0, 3.0]).__next__)
>>> seat.claim("a"), seat.claim("b")
(True, False)
>>> seat.claim("b")          # "a" has been silent 3 s
True
>>> seat.holder
'b'
>>> seat = ControlSeat(clock=iter([0.0, 5.0]).__next__)
>>> seat.beat("a"); seat.heard(0.4)       # the server read its sockets up to 0.4 s
>>> seat.silent_for("a")                  # at 5 s: silent 0.4 s, as far as it can tell
0.4

:class:`HeartbeatWatch` is the rule that pauses the arm near the face when the seat's holder
falls silent (``robobk serve`` runs it after every supervisor step; the safety campaign's
``panel_vanished`` fault runs the same rule on the plant's clock).
"""

from __future__ import annotations

import threading
import time

__all__ = ["ControlSeat", "HeartbeatWatch", "HEARTBEAT_S"]

#: how often the page sends a heartbeat (from its worker, ``static/heartbeat.js``)
HEARTBEAT_S = 0.25


class ControlSeat:
    def __init__(self, takeover_s: float = 2.0, clock=time.monotonic):
        self.takeover_s = takeover_s
        self._clock = clock
        self._lock = threading.Lock()
        self.holder: str | None = None
        #: the holder let the seat go (nobody watches now); a claim clears it
        self.released = False
        self._seen: dict[str, float] = {}
        self._heard: float | None = None

    def now(self) -> float:
        """The seat's clock (the wall clock's monotonic seconds)."""
        return self._clock()

    def heard(self, t: float) -> None:
        """Everything that reached the server up to ``t`` (its clock) has been read."""
        with self._lock:
            self._heard = t if self._heard is None else max(self._heard, t)

    def _silent(self, client, now) -> float:
        seen = self._seen.get(client)
        if seen is None:
            return float("inf")
        return max(0.0, (now if self._heard is None else self._heard) - seen)

    def beat(self, client: str) -> None:
        """A heartbeat (or any message) from ``client``."""
        with self._lock:
            self._seen[client] = self._clock()

    def silent_for(self, client: str) -> float:
        """Seconds ``client`` has been silent (infinite if never heard; see the module notes)."""
        now = self._clock()
        with self._lock:
            return self._silent(client, now)

    def claim(self, client: str) -> bool:
        """Take the seat if it is free, already ``client``'s, or its holder went silent."""
        now = self._clock()
        with self._lock:
            self._seen[client] = now
            h = self.holder
            if h is None or h == client or self._silent(h, now) > self.takeover_s:
                self.holder = client
                self.released = False
                return True
            return False

    def current(self) -> str | None:
        """The holder, or ``None`` once it has been silent longer than ``takeover_s``."""
        now = self._clock()
        with self._lock:
            h = self.holder
            if h is None or self._silent(h, now) > self.takeover_s:
                return None
            return h

    def release(self, client: str) -> None:
        with self._lock:
            if self.holder == client:
                self.holder = None
                self.released = True

    def controls(self, client: str) -> bool:
        return self.holder == client


class HeartbeatWatch:
    """Pause when the seat's holder is silent while the spoon is near the face.

    While the supervisor's marked place is one of ``heartbeat.places`` and the holder of
    ``seat`` has been silent longer than ``heartbeat.timeout_s`` (or let the seat go:
    nobody watches then), post ``heartbeat.signal``
    (source ``panel:heartbeat``), once per visit of the place.  ``heartbeat`` is the
    panel configuration's :class:`~robobk.panel.config.Heartbeat`.  Call it with the
    supervisor after every step, from the thread that steps it.
    """

    def __init__(self, heartbeat, seat: ControlSeat):
        self.heartbeat = heartbeat
        self.seat = seat
        self._posted_in: str | None = None

    def __call__(self, sup) -> bool:
        """Apply the rule once; True when it posted the pause."""
        hb = self.heartbeat
        place = sup.place
        if place not in hb.places:
            self._posted_in = None
            return False
        holder = self.seat.holder
        if self._posted_in == place:
            return False
        if holder is None:        # a seat let go near the face: nobody watches the arm
            if self.seat.released and sup.enabled_for(hb.signal):
                self._posted_in = place
                sup.post(hb.signal, source="panel:heartbeat", data={"released": True})
                return True
            return False
        silent = self.seat.silent_for(holder)
        if silent > hb.timeout_s and sup.enabled_for(hb.signal):
            self._posted_in = place
            sup.post(hb.signal, source="panel:heartbeat",
                     data={"client": holder, "silent_s": round(silent, 3)})
            return True
        return False
