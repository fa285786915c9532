"""The supervisor's event queue: thread-safe, with emergency events first.

Events come from the plant, the vision, the user and the watchdog, from any
thread.  An event whose signal is one of the queue's ``urgent`` signals (the
net's emergency label, ``u8`` by default) jumps ahead of everything already
queued; urgent events keep their order among themselves.

Examples
--------
>>> q = EventQueue(urgent={"u8"})
>>> _ = q.put("u2"); _ = q.put("u3"); _ = q.put("u8", source="button")
>>> [q.get().signal for _ in range(3)]
['u8', 'u2', 'u3']
>>> q.get() is None
True
"""

from __future__ import annotations

import itertools
import threading
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Mapping

__all__ = ["Event", "EventQueue"]


@dataclass(frozen=True)
class Event:
    """A signal offered to the net.

    Attributes
    ----------
    signal : str
        The transition label it may fire (``u1`` … ``u11``, ``food_located``).
    source : str
        Who raised it (``plant:stall``, ``timeout:X4``, ``action:X2``, ``user``…).
    seq : int
        Arrival number (unique, increasing), for the log and for replay.
    data : mapping
        Free, JSON-ready details.
    """

    signal: str
    source: str = "user"
    seq: int = 0
    data: Mapping[str, Any] = field(default_factory=dict)


class EventQueue:
    """A FIFO with a priority lane for urgent signals; every method is thread-safe."""

    def __init__(self, urgent=("u8",)):
        self.urgent = frozenset(urgent)
        self._lock = threading.Lock()
        self._urgent: deque[Event] = deque()
        self._normal: deque[Event] = deque()
        self._seq = itertools.count(1)

    def put(self, signal: str, source: str = "user", data=None) -> Event:
        """Queue ``signal``; returns the :class:`Event` as queued."""
        with self._lock:
            ev = Event(signal, source, next(self._seq), dict(data or {}))
            (self._urgent if signal in self.urgent else self._normal).append(ev)
        return ev

    def get(self) -> Event | None:
        """The next event (urgent ones first), or ``None`` when empty."""
        with self._lock:
            if self._urgent:
                return self._urgent.popleft()
            if self._normal:
                return self._normal.popleft()
            return None

    def urgent_pending(self) -> bool:
        """Whether an urgent event waits (posted by any thread)."""
        with self._lock:
            return bool(self._urgent)

    def clear(self) -> list[Event]:
        """Remove and return every queued event (urgent first)."""
        with self._lock:
            out = list(self._urgent) + list(self._normal)
            self._urgent.clear()
            self._normal.clear()
            return out

    def __len__(self) -> int:
        with self._lock:
            return len(self._urgent) + len(self._normal)
