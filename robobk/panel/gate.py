"""How many connections the panel's web server keeps, so that a Stop always gets through.

Each connection costs the server a file descriptor, and a process has a bounded number
(``RLIMIT_NOFILE``, often 1,024): a client that opens more sockets than that and sends
nothing (or a byte now and then) would leave no descriptor to accept anyone's Stop with.
:class:`Gate` keeps the open connections below that bound, leaving room for the server's
own files:

- at most ``connections.max_open`` connections (``models/panel.yaml``), and never more
  than the descriptor limit less ``connections.reserve_fds``;
- a new connection over the bound closes the *oldest* plain HTTP connection (a
  websocket, the pages' live state and heartbeat, is not closed for it): the newest —
  the one that just came to press Stop — is kept;
- an HTTP connection that has not completed a request within ``connections.slow_client_s``
  of opening (or of its previous answer) is closed: a client that dribbles its headers
  does not hold a descriptor for long;
- at most half the bound are long-lived connections — websockets and camera streams
  (``GET /api/camera.mjpg``) together (:meth:`Gate.websocket_ok`, :meth:`Gate.stream_ok`) —
  so short HTTP requests (a Stop is a POST) always have the other half; a camera stream is
  plain HTTP, so it is also among the connections a newcomer over the bound closes (the
  oldest first): a Stop is never refused for a stream;
- a connection receiving its answer (a camera stream) is not a slow *client*: the sweep
  closes only connections that have not completed a request.

:func:`gated_h11` makes the uvicorn protocol class that applies it (``robobk serve``).
"""

from __future__ import annotations

import asyncio
import resource
import time

__all__ = ["Gate", "gated_h11", "fd_limit"]


def fd_limit() -> int:
    """This process's soft limit on open file descriptors."""
    soft, _ = resource.getrlimit(resource.RLIMIT_NOFILE)
    return soft if soft != resource.RLIM_INFINITY else 1 << 20


class Gate:
    """The bound and the bookkeeping (see the module notes); ``limits`` is the panel
    configuration's :class:`~robobk.panel.config.Connections`."""

    def __init__(self, limits, clock=time.monotonic, nofile: int | None = None):
        self.limits = limits
        nofile = fd_limit() if nofile is None else nofile
        self.max_open = max(8, min(limits.max_open, nofile - limits.reserve_fds))
        self._clock = clock
        self._open: dict = {}         # transport -> [protocol, stamp], oldest first
        self.evicted = 0
        self.websockets = 0
        self.streams = 0              # camera streams (long-lived HTTP answers)

    def _is_http(self, transport, proto) -> bool:
        # uvicorn hands an upgraded connection to a websocket protocol on the same transport
        return transport.get_protocol() is proto

    def admit(self, transport, proto) -> None:
        self._open[transport] = [proto, self._clock()]
        self.prune()
        while len(self._open) > self.max_open:
            victim = next((t for t, (p, _) in self._open.items()
                           if t is not transport and self._is_http(t, p)), None)
            if victim is None:              # every other one a websocket: refuse this one
                victim = transport
            self._drop(victim)
            if victim is transport:
                return

    def active(self, transport) -> None:
        """``transport`` completed a request: its slow-client clock starts again."""
        if transport in self._open:
            self._open[transport][1] = self._clock()

    def forget(self, transport) -> None:
        self._open.pop(transport, None)

    def _drop(self, transport) -> None:
        self._open.pop(transport, None)
        self.evicted += 1
        transport.abort()

    def prune(self) -> None:
        for t in [t for t in self._open if t.is_closing()]:
            self._open.pop(t, None)

    def sweep(self) -> None:
        """Close every HTTP connection silent past ``slow_client_s``."""
        self.prune()
        now = self._clock()
        for t, (p, stamp) in list(self._open.items()):
            if self._is_http(t, p) and not _answering(p) and now - stamp > self.limits.slow_client_s:
                self._drop(t)

    def _long_lived_ok(self) -> bool:
        return self.websockets + self.streams < max(1, self.max_open // 2)

    def websocket_ok(self) -> bool:
        """Room for one more websocket (websockets and streams: at most half the bound)."""
        return self._long_lived_ok()

    def stream_ok(self) -> bool:
        """Room for one more camera stream (the same half as the websockets)."""
        return self._long_lived_ok()

    @property
    def open_count(self) -> int:
        return len(self._open)

    async def sweeper(self) -> None:
        while True:
            await asyncio.sleep(min(1.0, self.limits.slow_client_s / 2))
            self.sweep()


def _answering(proto) -> bool:
    """Is ``proto``'s connection receiving an answer it asked for (its request complete)?"""
    cycle = getattr(proto, "cycle", None)
    return bool(cycle is not None and cycle.response_started and not cycle.response_complete)


def gated_h11(gate: Gate):
    """uvicorn's h11 protocol class, each connection admitted by ``gate``."""
    from uvicorn.protocols.http.h11_impl import H11Protocol

    class GatedH11(H11Protocol):
        def connection_made(self, transport):
            super().connection_made(transport)
            gate.admit(transport, self)

        def connection_lost(self, exc):
            gate.forget(self.transport)
            super().connection_lost(exc)

        def on_response_complete(self):
            gate.active(self.transport)
            super().on_response_complete()

    return GatedH11
