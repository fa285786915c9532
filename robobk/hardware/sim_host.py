"""A protocol host for the simulated firmware on the manual clock: cycle-exact and repeatable.

:class:`SteppedHost` talks to a :class:`~robobk.hardware.sim.SimFirmware` started with
``clock="manual"``: every frame goes into the UART at a simulated cycle the caller chose
(``inject``), simulated time advances only in :meth:`SteppedHost.run`, and the replies and
events are read from the pseudo-terminal after each run.  The same calls give the same run,
cycle for cycle, whatever the load of the host; that is what a measurement at chosen phases
of the firmware's main loop needs (:func:`estop_latency_sweep`).  :class:`~robobk.hardware.Link`
is the host for everything else (wall-clock timeouts, retransmission, a heartbeat thread).

Examples
--------
>>> from robobk.hardware.sim import SimFirmware
>>> with SimFirmware(clock="manual") as sim:
...     host = SteppedHost(sim)
...     st = host.command(Command.STATUS)
...     host.close()
>>> st.fields["homed"]
0
"""

from __future__ import annotations

import os
import termios
import tty

from .errors import SimulatorError
from .frames import Ack, EventMessage, FrameDecoder, Nak, decode_message, encode_command, encode_frame
from .protocol_gen import CONFIG_DEFAULT, LOADCELL_HZ, WATCHDOG_MS, Command, Config, Event
from .sim import F_CPU

__all__ = ["SteppedHost", "estop_latency_sweep", "contact_halt_sweep", "newtons_to_counts", "MS"]

MS = F_CPU // 1000   # cycles per millisecond


class SteppedHost:
    """Frames in at chosen cycles, replies and events out; see the module notes.

    Every :meth:`run` is cut into slices of at most ``heartbeat_ms`` with a STATUS sent
    between them while ``heartbeat`` is on, so the firmware's host watchdog stays fed.
    """

    def __init__(self, sim, heartbeat_ms: float = WATCHDOG_MS * 0.4):
        if sim.clock_mode != "manual":
            raise SimulatorError(f"SteppedHost needs a SimFirmware on the manual clock, found {sim.clock_mode!r}")
        self.sim = sim
        self._fd = os.open(sim.port, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        tty.setraw(self._fd, termios.TCSANOW)
        self._dec = FrameDecoder(clock=lambda: 0.0)   # simulated time: no inter-byte timeout
        self.seq = 0
        self.messages: list = []          # every reply and event received, in order
        self.heartbeat = True
        self.heartbeat_cycles = int(heartbeat_ms * MS)
        self._last_sent = sim.status().cycle
        # bytes sent before the firmware has set its UART up are lost: start after BOOT
        self.heartbeat = False
        for _ in range(200):
            if any(isinstance(m, EventMessage) and m.kind == Event.BOOT for m in self.messages):
                break
            self.run(MS)
        else:
            raise SimulatorError("expected the firmware's BOOT event within 200 ms of simulated time, found none")
        self.heartbeat = True

    def close(self):
        os.close(self._fd)

    # -- the wire ------------------------------------------------------------------------------
    def send(self, cmd: Command, *args: int) -> int:
        """Queue one command frame into the UART now; returns its seq."""
        seq = self.seq
        self.seq = (self.seq + 1) & 0xFF
        self._last_sent = int(self.sim.inject(encode_frame(seq, encode_command(cmd, *args)))["cycle"])
        return seq

    def _read(self):
        while True:
            try:
                data = os.read(self._fd, 4096)
            except BlockingIOError:
                return
            if not data:
                return
            for seq, payload in self._dec.feed(data):
                m = decode_message(seq, payload)
                if m is not None:
                    self.messages.append(m)

    def run(self, cycles: int) -> int:
        """Advance simulated time by ``cycles`` (heartbeats between slices); returns the cycle."""
        end = self.sim.status().cycle + int(cycles)
        while True:
            now = self.sim.status().cycle
            if now >= end:
                break
            if self.heartbeat and now - self._last_sent >= self.heartbeat_cycles:
                self.send(Command.STATUS)
            step = end - now
            if self.heartbeat:
                step = min(step, max(1, self._last_sent + self.heartbeat_cycles - now))
            self.sim.run(step)
            self._read()
        return end

    # -- commands and events -------------------------------------------------------------------
    def command(self, cmd: Command, *args: int, within_ms: float = 20.0):
        """Send ``cmd`` and run until its reply (an Ack or a Nak) is in; returns the reply."""
        seq = self.send(cmd, *args)
        for _ in range(int(within_ms)):
            self.run(MS)
            for m in self.messages:
                if isinstance(m, (Ack, Nak)) and m.seq == seq:
                    return m
        raise SimulatorError(f"no reply to {cmd.name} (seq {seq}) within {within_ms} ms of simulated time")

    def wait_event(self, kind: Event, within_ms: float = 2000.0, slice_ms: float = 5.0):
        """Run until an event of ``kind`` not yet taken is in; returns it (and takes it)."""
        waited = 0.0
        while waited <= within_ms:
            for i, m in enumerate(self.messages):
                if isinstance(m, EventMessage) and m.kind == kind:
                    return self.messages.pop(i)
            self.run(int(slice_ms * MS))
            waited += slice_ms
        raise SimulatorError(f"no {kind.name} event within {within_ms} ms of simulated time")


def _ok(reply, what: str):
    if not isinstance(reply, Ack):
        raise SimulatorError(f"{what}: expected an ACK, found {reply}")
    return reply


def _configure(host, speed, accel):
    """Every axis at ``speed``/``accel``, fast homing."""
    for ax in range(4):
        _ok(host.command(Command.SET_CONFIG, Config.MAX_SPEED, ax, speed), "MAX_SPEED")
        _ok(host.command(Command.SET_CONFIG, Config.ACCEL, ax, accel), "ACCEL")
    for ax in range(3):
        _ok(host.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, 5000), "HOMING_SPEED")


def estop_latency_sweep(sim, offsets_us, speed: int = 20000, accel: int = 200000,
                        cruise_steps: int = 2000) -> list[dict]:
    """ESTOP frame to last step pulse, once per offset, during a 4-axis move at ``speed``.

    For each offset: reset the alarm, enable, home, start a long 4-axis move, run until
    axis 0 has made ``cruise_steps`` pulses (past the ramp), then ``offset`` more µs, and
    send ESTOP with the heartbeat off.  Offsets spread over a planner segment
    (``SEGMENT_TICKS / STEP_TICK_HZ``) put the frame at every phase of the main loop.
    Returns one dict per offset: ``latency_us`` (the frame's last byte in, the harness'
    ``rx_last``, to the last pulse; 0 when no pulse came after that byte),
    ``drives_off_us`` (that byte to the drivers' enable pin going off), ``pulses_after``
    (pulses from 5 to 25 ms after the frame was sent: must be 0), ``drives_off`` and
    ``acked`` (the protocol answered the frame with an ACK of its seq).
    """
    host = SteppedHost(sim)
    try:
        _configure(host, speed, accel)
        out = []
        for off in offsets_us:
            host.heartbeat = True
            host.command(Command.RESET_ALARM)
            _ok(host.command(Command.ENABLE), "ENABLE")
            _ok(host.command(Command.HOME, 0x0F), "HOME")
            host.wait_event(Event.HOMED)
            pos = _ok(host.command(Command.STATUS), "STATUS").fields
            _ok(host.command(Command.MOVE, *(pos[f"pos{i}"] + 60000 for i in range(4)), 0), "MOVE")
            start = sim.status().steps[0]
            while sim.status().steps[0] < start + cruise_steps:
                host.run(5 * MS)
            host.heartbeat = False
            host.run(int(off * MS / 1000))
            seq = host.send(Command.ESTOP)
            host.run(5 * MS)
            s1 = sim.status()
            host.run(20 * MS)
            s2 = sim.status()
            rx_last = int(s2.raw["rx_last"])
            us = lambda c: round(c * 1e6 / F_CPU, 1)  # noqa: E731
            out.append({"offset_us": off,
                        "latency_us": us(max(0, s2.last_step - rx_last)),
                        "drives_off_us": us(int(s2.raw["en_change"]) - rx_last),
                        "pulses_after": sum(s2.steps) - sum(s1.steps),
                        "drives_off": not s2.enabled,
                        "acked": any(isinstance(m, Ack) and m.seq == seq and m.command == Command.ESTOP
                                     for m in host.messages)})
            host.messages.clear()
        return out
    finally:
        host.close()


def newtons_to_counts(newtons: float, tare: int = CONFIG_DEFAULT[Config.LOAD_TARE][0],
                      scale: int = CONFIG_DEFAULT[Config.LOAD_SCALE][0]) -> int:
    """The HX711 reading (counts) of a force in N on the spoon's cell, positive = pressing down,
    for a cell with ``tare`` and ``scale`` (counts per N; the firmware's defaults)."""
    return max(-0x7FFFFF, min(0x7FFFFE, round(tare + newtons * scale)))


def contact_halt_sweep(sim, phases_ms, newtons: float, speed: int = 4000, accel: int = 40000,
                       steps: int = 2400) -> list[dict]:
    """A contact force on the spoon's cell at chosen moments of a move, and what it stopped.

    For each ``phases_ms`` entry ``(ms, frac)``: reset the alarm, enable, home, start a
    ``steps``-step move of J1-J3 at ``speed``/``accel`` (its ramps take ``speed / accel`` s),
    run ``ms`` into it (during the ramp up, the cruise or the ramp down), then on to ``frac``
    of the HX711's period after its last read (0.02: the force comes just after a sample was
    taken, so it waits a whole period for the next), and set the HX711's reading to
    ``newtons``.  Returns one dict per phase: ``last_pulse_ms`` (the force's onset to the last
    step pulse; 0 when none came after it), ``drives_off_ms`` (onset to the enable pin going
    off), ``pulses_after`` (pulses from 20 to 40 ms after the onset: must be 0), ``moving``
    (pulses came in the 5 ms before the onset), ``drives_off`` and ``alarm`` (STATUS after)."""
    host = SteppedHost(sim)
    try:
        _configure(host, speed, accel)
        out = []
        period = F_CPU // LOADCELL_HZ
        for ph, frac in phases_ms:
            sim.ctl(f"hx711 {newtons_to_counts(0.0)}")
            host.run(20 * MS)                       # a sample without the force
            host.command(Command.RESET_ALARM)
            _ok(host.command(Command.ENABLE), "ENABLE")
            _ok(host.command(Command.HOME, 0x0F), "HOME")
            host.wait_event(Event.HOMED)
            pos = _ok(host.command(Command.STATUS), "STATUS").fields
            _ok(host.command(Command.MOVE, *(pos[f"pos{i}"] + (steps if i < 3 else 0) for i in range(4)), 0),
                "MOVE")
            host.run(int((ph - 5) * MS))
            before = sum(sim.status().steps)
            host.run(5 * MS)
            st = sim.status()
            host.run(max(1, (int(st.raw["hx_last_read"]) + int(frac * period) - st.cycle) % period))
            onset = int(sim.ctl(f"hx711 {newtons_to_counts(newtons)}")["cycle"])
            moving = sum(sim.status().steps) > before
            host.run(20 * MS)
            s1 = sim.status()
            host.run(20 * MS)
            s2 = sim.status()
            st = _ok(host.command(Command.STATUS), "STATUS").fields
            ms = lambda c: round(c * 1000 / F_CPU, 3)  # noqa: E731
            out.append({"phase_ms": ph, "sample_phase": frac, "moving": moving,
                        "last_pulse_ms": ms(max(0, s2.last_step - onset)),
                        "drives_off_ms": ms(int(s2.raw["en_change"]) - onset),
                        "pulses_after": sum(s2.steps) - sum(s1.steps),
                        "drives_off": not s2.enabled, "alarm": st["alarm"]})
            host.messages.clear()
        return out
    finally:
        host.close()
