"""Frames of the RoboBK wire protocol: CRC, encoding, a stream decoder, message decoding.

A frame is ``<len><seq><payload><crc16 hi><crc16 lo><sync>``; ``len`` counts every byte,
the CRC (CRC-16/CCITT-FALSE) covers len, seq and payload.  The constants come from
:mod:`robobk.hardware.protocol_gen`, generated from ``protocol/robobk-protocol.yaml``.

Examples
--------
>>> f = encode_frame(7, bytes([Command.PING]))
>>> f.hex()
'060701f78a7e'
>>> list(FrameDecoder().feed(f))
[(7, b'\\x01')]
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

from .protocol_gen import (ARGS_FORMAT, CRC_INIT, CRC_POLY, EVENT_FIELDS, EVENT_FORMAT,
                           MAX_LEN, MIN_LEN, REPLY_FIELDS, REPLY_FORMAT, SYNC, Command, Error,
                           Event, Reply)

__all__ = ["crc16", "encode_frame", "FrameDecoder", "encode_command", "decode_message",
           "Ack", "Nak", "EventMessage", "Message"]


def _table():
    out = []
    for i in range(256):
        c = i << 8
        for _ in range(8):
            c = ((c << 1) ^ CRC_POLY) if c & 0x8000 else (c << 1)
        out.append(c & 0xFFFF)
    return out


_CRC = _table()


def crc16(data: bytes, crc: int = CRC_INIT) -> int:
    """CRC-16/CCITT-FALSE of ``data``.

    >>> hex(crc16(b"123456789"))
    '0x29b1'
    """
    for b in data:
        crc = ((crc << 8) & 0xFFFF) ^ _CRC[((crc >> 8) ^ b) & 0xFF]
    return crc


def encode_frame(seq: int, payload: bytes) -> bytes:
    """One frame around ``payload``; raises ValueError when it would exceed MAX_LEN."""
    n = len(payload) + 5
    if not payload or n > MAX_LEN:
        raise ValueError(f"payload of {len(payload)} bytes: expected 1..{MAX_LEN - 5}")
    head = bytes([n, seq & 0xFF]) + bytes(payload)
    c = crc16(head)
    return head + bytes([c >> 8, c & 0xFF, SYNC])


@dataclass
class FrameDecoder:
    """Byte-stream frame parser: the same state machine as the firmware's ``FrameParser``.

    ``feed(data)`` yields ``(seq, payload)`` for every valid frame; bad frames are counted
    in ``crc_errors`` and ``frame_errors`` and skipped (resynchronising on SYNC).
    """

    buf: bytearray = field(default_factory=bytearray)
    discard: bool = False
    crc_errors: int = 0
    frame_errors: int = 0

    def reset(self):
        self.buf.clear()
        self.discard = False

    def feed(self, data: bytes):
        for b in data:
            if self.discard:
                if b == SYNC:
                    self.discard = False
                continue
            if not self.buf:
                if b == SYNC:
                    continue
                if b < MIN_LEN or b > MAX_LEN:
                    self.discard = True
                    self.frame_errors += 1
                    continue
            self.buf.append(b)
            if len(self.buf) < self.buf[0]:
                continue
            frame = bytes(self.buf)
            self.buf.clear()
            if frame[-1] != SYNC:
                self.discard = True
                self.frame_errors += 1
                continue
            if crc16(frame[:-3]) != (frame[-3] << 8 | frame[-2]):
                self.crc_errors += 1
                continue
            yield frame[1], frame[2:-3]


def encode_command(cmd: Command, *args: int) -> bytes:
    """The payload of a command: its code and its packed arguments."""
    cmd = Command(cmd)
    fmt = ARGS_FORMAT[cmd]
    try:
        return bytes([cmd]) + struct.pack(fmt, *args)
    except struct.error as exc:
        raise ValueError(f"{cmd.name} arguments {args!r}: {exc}") from None


@dataclass(frozen=True)
class Ack:
    """ACK of ``command`` with its reply fields."""

    seq: int
    command: Command
    fields: dict


@dataclass(frozen=True)
class Nak:
    """NAK of ``command`` (``None`` for a frame the firmware could not read, the raw code
    for a command the protocol does not define)."""

    seq: int
    command: Command | int | None
    error: Error


@dataclass(frozen=True)
class EventMessage:
    """An unsolicited event from the firmware."""

    seq: int
    kind: Event
    fields: dict


Message = Ack | Nak | EventMessage
_COMMANDS = {int(c) for c in Command}


def decode_message(seq: int, payload: bytes) -> Message | None:
    """Decode a frame payload sent by the firmware; ``None`` if it is not one."""
    kind = payload[0]
    body = payload[1:]
    try:
        if kind == Reply.ACK and body:
            cmd = Command(body[0])
            vals = struct.unpack(REPLY_FORMAT[cmd], body[1:])
            return Ack(seq, cmd, dict(zip(REPLY_FIELDS[cmd], vals)))
        if kind == Reply.NAK and len(body) == 2:
            code = body[0]
            cmd = (Command(code) if code in _COMMANDS else code) if code else None
            return Nak(seq, cmd, Error(body[1]))
        ev = Event(kind)
        vals = struct.unpack(EVENT_FORMAT[ev], body)
        return EventMessage(seq, ev, dict(zip(EVENT_FIELDS[ev], vals)))
    except (ValueError, struct.error):
        return None
