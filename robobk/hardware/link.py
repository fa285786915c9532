"""The host end of the serial link to the RoboBK firmware.

:class:`Link` opens any pyserial URL (``/dev/ttyACM0``, ``socket://host:port``, ``loop://``),
frames commands with sequence numbers, waits for the matching ACK/NAK, retransmits on a
timeout or a CRC NAK, delivers events to a queue, keeps the firmware's 250 ms watchdog fed
from a heartbeat thread, and reopens a port that disappeared.

The heartbeat's period is measured on the firmware's clock (``clock``: the host's monotonic
clock on the arm, the simulated time under simavr), and :meth:`Link.gate_heartbeat` ties it
to the supervisor loop's progress: a hung loop stops the heartbeats, so the firmware's
watchdog fires and latches its alarm.

Examples
--------
>>> link = Link("loop://", heartbeat=None, handshake=False)   # echoes our own frames
>>> link.send_raw(encode_frame(1, bytes([Command.PING])))
>>> link.close()
"""

from __future__ import annotations

import errno
import queue
import random
import threading
import time

import serial

from .errors import (CommandRejected, LinkClosed, LinkError, LinkTimeout, PortBusy,
                     PortNotFound, PortPermission, ProtocolMismatch)
from .frames import Ack, EventMessage, FrameDecoder, Nak, decode_message, encode_command, encode_frame
from .protocol_gen import BAUD, F_CPU, PROTOCOL_VERSION, WATCHDOG_MS, Command, Error

__all__ = ["Link", "open_port"]

# what a port raises when its device or connection went away (pyserial's socket:// raises
# TypeError/AttributeError when used while being closed by the other thread)
_PORT_ERRORS = (serial.SerialException, OSError, TypeError, AttributeError)


def open_port(url: str, baudrate: int = BAUD, timeout: float = 0.02, exclusive: bool = True):
    """Open a pyserial port, turning failures into :mod:`robobk.hardware.errors`."""
    kw = {"baudrate": baudrate, "timeout": timeout}
    if "://" not in url:
        kw["exclusive"] = exclusive
    try:
        return serial.serial_for_url(url, **kw)
    except serial.SerialException as exc:
        text = str(exc)
        code = getattr(exc, "errno", None)
        if code == errno.ENOENT or "No such file" in text or "could not open port" in text and "[Errno 2]" in text:
            raise PortNotFound(f"serial port {url}: expected an existing port, found none "
                               "(is the board plugged in? `ls /dev/ttyACM* /dev/ttyUSB*`)") from None
        if code in (errno.EBUSY, errno.EAGAIN) or "exclusively lock" in text or "busy" in text.lower():
            raise PortBusy(f"serial port {url}: expected a free port, found it held by another "
                           "program (close the Arduino IDE serial monitor or other robobk runs)") from None
        if code == errno.EACCES or "Permission denied" in text:
            raise PortPermission(f"serial port {url}: permission denied (add yourself to the "
                                 "'dialout' group)") from None
        raise LinkError(f"serial port {url}: {text}") from None
    except (ValueError, KeyError) as exc:      # a malformed URL (loop://?logging=bogus: KeyError)
        raise LinkError(f"serial port {url}: expected a port or a valid pyserial URL, found "
                        f"{type(exc).__name__} {str(exc)[:60]}") from None


class Link:
    """A framed, acknowledged, watchdog-fed link to the firmware.

    Parameters
    ----------
    url : str
        Any pyserial URL.
    heartbeat : float or None
        Seconds between heartbeats (PING when nothing else was sent); ``None`` for none.
        Defaults to 40 % of the firmware watchdog.
    timeout : float
        Seconds to wait for a reply before retransmitting.
    retries : int
        Retransmissions before :class:`LinkTimeout`.
    handshake : bool
        PING on open and check the protocol version.
    reconnect : bool
        Reopen the port when it disappears.
    clock : callable, optional
        Seconds on the firmware's clock; the heartbeat's period is measured on it.  Default:
        the simulated time of ``sim_clock`` when given, else the host's monotonic clock.  A
        test against the simulator in real time passes the simulator's clock
        (``lambda: sim.clock.seconds``): on a loaded host the simulated time runs slower or
        faster than the wall clock, and the firmware measures the line's silence in it.
    sim_clock : robobk.hardware.sim.SimClock, optional
        The firmware runs in lockstep with this host (simavr): while a command waits for
        its reply, the firmware is granted ``GRANT_S`` of simulated time (the line and the
        firmware take their time in simulated time, not the host's), ``EXTEND_S`` more each
        ``EXTEND_AFTER_S`` of wall time it waits at that horizon, and an attempt without a
        reply after ``SIM_TIMEOUT_S`` of simulated time is retransmitted.  The heartbeat's
        PING then waits for no reply (it grants no time: the firmware's time is the loop's
        to give).
    """

    #: lockstep: how far ahead of its clock the firmware may run while a reply is awaited,
    #: and how much simulated time an attempt may take before it is retransmitted
    GRANT_S = 0.005
    EXTEND_S = 0.002
    EXTEND_AFTER_S = 0.01
    SIM_TIMEOUT_S = 0.04

    def __init__(self, url, heartbeat=WATCHDOG_MS * 0.4e-3, timeout=0.1, retries=5,
                 handshake=True, reconnect=True, baudrate=BAUD, boot_wait=2.0, sim_clock=None,
                 clock=None):
        self.url = url
        self.baudrate = baudrate
        self.timeout = timeout
        self.retries = retries
        self.reconnect_enabled = reconnect
        self.sim_clock = sim_clock
        if clock is None:
            clock = (lambda: sim_clock.seconds) if sim_clock is not None else time.monotonic
        self.clock = clock
        self._hb_alive = None                  # gate_heartbeat(): the loop's progress
        self.events: queue.Queue[EventMessage] = queue.Queue()
        self.stats = {"sent": 0, "retransmits": 0, "crc_naks": 0, "frame_naks": 0, "reconnects": 0}
        self._decoder = FrameDecoder()
        self._seq = random.randrange(256)
        self._lock = threading.Lock()          # one command on the wire at a time
        self._reopen_lock = threading.Lock()
        self._cond = threading.Condition()
        self._replies: dict[int, Ack | Nak] = {}
        self._crc_nak = False
        self._closed = False
        self._last_tx = clock()
        self._listeners = []
        self._port = open_port(url, baudrate)
        self._reader = threading.Thread(target=self._read_loop, name="robobk-link-rx", daemon=True)
        self._reader.start()
        self._hb_stop = threading.Event()
        self._hb_thread = None
        if handshake:
            self.handshake(boot_wait)
        if heartbeat:
            self.start_heartbeat(heartbeat)

    # -- lifecycle -------------------------------------------------------------------------
    def handshake(self, wait: float = 2.0) -> dict:
        """PING until the firmware answers (a real Uno reboots when the port opens)."""
        deadline = time.monotonic() + wait
        while True:
            try:
                info = self.command(Command.PING)
                break
            except LinkTimeout:
                if time.monotonic() > deadline:
                    raise LinkTimeout(f"{self.url}: expected the firmware to answer PING, "
                                      f"found silence for {wait:.1f} s") from None
        if info["protocol"] != PROTOCOL_VERSION:
            raise ProtocolMismatch(f"{self.url}: expected protocol {PROTOCOL_VERSION}, found "
                                   f"{info['protocol']} (reflash the firmware)")
        return info

    def close(self):
        """Stop the heartbeat and the reader and close the port."""
        self._closed = True
        self.stop_heartbeat()
        with self._cond:
            self._cond.notify_all()
        try:
            self._port.close()
        except Exception:  # noqa: BLE001 - closing a dead port
            pass
        if self._reader.is_alive() and threading.current_thread() is not self._reader:
            self._reader.join(timeout=1.0)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- heartbeat ----------------------------------------------------------------------------
    def start_heartbeat(self, period: float = WATCHDOG_MS * 0.4e-3):
        """Keep the watchdog fed: PING whenever nothing was acknowledged for ``period``
        seconds of :attr:`clock` (and, once :meth:`gate_heartbeat` was called, only while
        the loop is alive)."""
        self.stop_heartbeat()
        stop = self._hb_stop = threading.Event()
        # the clock may run faster than the wall clock (a simulator catching up): look often
        poll = min(period / 2, 0.005) if self.clock is not time.monotonic else period / 2

        def beat():
            # this thread's own event: a later start_heartbeat() must not revive it
            while not stop.wait(poll):
                alive = self._hb_alive
                if alive is not None and not alive():
                    continue                   # the loop hangs: let the firmware's watchdog fire
                if self.clock() - self._last_tx >= period:
                    try:
                        if self.sim_clock is not None:
                            self._ping_unacknowledged()
                        else:
                            self.command(Command.PING)
                    except LinkError:
                        pass

        self._hb_thread = threading.Thread(target=beat, name="robobk-link-hb", daemon=True)
        self._hb_thread.start()

    def gate_heartbeat(self, alive) -> None:
        """From now on the heartbeat PINGs only while ``alive()`` is true: the supervisor
        loop made progress within its watchdog's timeout
        (:meth:`robobk.supervisor.Watchdog.alive`).  ``None`` ungates it."""
        self._hb_alive = alive

    def _ping_unacknowledged(self) -> None:
        """A PING frame, its reply not awaited (lockstep: waiting would grant time)."""
        with self._lock:
            self._seq = (self._seq + 1) & 0xFF
            frame = encode_frame(self._seq, encode_command(Command.PING))
            self.send_raw(frame)
            self._last_tx = self.clock()

    def stop_heartbeat(self):
        """Stop feeding the watchdog (the firmware then stops itself within 250 ms)."""
        self._hb_stop.set()
        t = self._hb_thread
        if t and t.is_alive() and threading.current_thread() is not t:
            # a PING in flight ends within its retransmissions: after this, no heartbeat
            # frame goes out (a watchdog test relies on the silence)
            t.join(timeout=(self.retries + 1) * self.timeout + 1.0)
        self._hb_thread = None

    # -- events ---------------------------------------------------------------------------------
    def add_listener(self, fn):
        """Call ``fn(event)`` from the reader thread for every event."""
        self._listeners.append(fn)

    def wait_event(self, kind=None, timeout: float = 1.0, where=None) -> EventMessage:
        """The next event of ``kind`` (any if None) matching ``where``; LinkTimeout if none."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                name = kind.name if kind is not None else "any"
                raise LinkTimeout(f"{self.url}: expected event {name} within {timeout} s, found none")
            try:
                ev = self.events.get(timeout=left)
            except queue.Empty:
                continue
            if (kind is None or ev.kind == kind) and (where is None or where(ev)):
                return ev

    def drain_events(self) -> list[EventMessage]:
        out = []
        while True:
            try:
                out.append(self.events.get_nowait())
            except queue.Empty:
                return out

    # -- commands --------------------------------------------------------------------------------
    def command(self, cmd: Command, *args: int, check: bool = True) -> dict:
        """Send ``cmd`` and return its reply fields; NAK raises :class:`CommandRejected`.

        With ``check=False`` a NAK returns ``{"error": Error}`` instead.
        """
        cmd = Command(cmd)
        payload = encode_command(cmd, *args)
        with self._lock:
            self._seq = (self._seq + 1) & 0xFF
            seq = self._seq
            frame = encode_frame(seq, payload)
            reply = self._exchange(seq, cmd, frame)
        if isinstance(reply, Nak):
            if check:
                raise CommandRejected(cmd, reply.error)
            return {"error": reply.error}
        return reply.fields

    def _exchange(self, seq, cmd, frame):
        for attempt in range(self.retries + 1):
            if attempt:
                self.stats["retransmits"] += 1
            with self._cond:
                self._replies.pop(seq, None)
                self._crc_nak = False
            self.send_raw(frame)
            deadline = time.monotonic() + self.timeout
            clk = self.sim_clock
            if clk is not None:
                # lockstep: enough simulated time for the frame, the firmware and the reply;
                # more only while the harness waits at the horizon with no reply (the bytes
                # may sit in the kernel's pty buffers for a while on a loaded host: the sim
                # must not run on meanwhile), up to SIM_TIMEOUT_S per attempt
                c0 = clk.cycle
                sim_deadline = c0 + int(self.SIM_TIMEOUT_S * F_CPU)
                clk.grant_until(c0 + int(self.GRANT_S * F_CPU))
                extended = time.monotonic()
            with self._cond:
                while True:
                    r = self._replies.get(seq)
                    if r is not None and r.command == cmd:
                        self._last_tx = self.clock()   # a valid frame fed the watchdog
                        return r
                    if self._crc_nak or self._closed:
                        break
                    left = deadline - time.monotonic()
                    if left <= 0:
                        break
                    if clk is not None:
                        now = clk.cycle
                        if now >= sim_deadline:
                            break
                        if now >= clk.granted and time.monotonic() - extended > self.EXTEND_AFTER_S:
                            clk.grant_until(min(sim_deadline, now + int(self.EXTEND_S * F_CPU)))
                            extended = time.monotonic()
                        left = min(left, 0.001)
                    self._cond.wait(left)
                if self._closed:
                    raise LinkClosed(f"{self.url}: link closed while waiting for {cmd.name}")
        raise LinkTimeout(f"{self.url}: expected a reply to {cmd.name}, found none after "
                          f"{self.retries + 1} tries of {self.timeout * 1000:.0f} ms")

    def send_raw(self, data: bytes):
        """Write bytes as they are (tests use this to send corrupted frames)."""
        for attempt in range(2):
            port = self._port
            try:
                port.write(data)
                self.stats["sent"] += 1
                return
            except _PORT_ERRORS as exc:
                if attempt or not self._try_reconnect(port):
                    raise LinkClosed(f"{self.url}: write failed: {exc}") from None

    # -- reader --------------------------------------------------------------------------------
    def _read_loop(self):
        while not self._closed:
            port = self._port
            try:
                # whatever has arrived, or wait (up to the port timeout) for one byte
                data = port.read(max(1, port.in_waiting))
            except _PORT_ERRORS:
                if self._closed or not self._try_reconnect(port):
                    time.sleep(0.05)
                continue
            if not data:
                continue
            for seq, payload in self._decoder.feed(data):
                msg = decode_message(seq, payload)
                if msg is None:
                    continue
                if isinstance(msg, EventMessage):
                    self.events.put(msg)
                    for fn in list(self._listeners):
                        fn(msg)
                    continue
                with self._cond:
                    if isinstance(msg, Nak) and msg.command is None:
                        # the firmware could not read a frame (bad CRC or bad COBS): the
                        # command in flight is retransmitted at once
                        key = "crc_naks" if msg.error == Error.CRC else "frame_naks"
                        self.stats[key] += 1
                        self._crc_nak = True
                    else:
                        self._replies[msg.seq] = msg
                    self._cond.notify_all()

    def _try_reconnect(self, failed) -> bool:
        """Reopen the URL after ``failed`` (the port object that raised) broke."""
        if not self.reconnect_enabled or self._closed:
            return False
        with self._reopen_lock:
            if self._port is not failed:       # the other thread already reopened it
                return True
            try:
                failed.close()
            except Exception:  # noqa: BLE001 - closing a dead port
                pass
            for _ in range(20):
                if self._closed:
                    return False
                try:
                    self._port = open_port(self.url, self.baudrate)
                except LinkError:
                    time.sleep(0.1)
                    continue
                self._decoder.reset()
                self.stats["reconnects"] += 1
                return True
        return False

