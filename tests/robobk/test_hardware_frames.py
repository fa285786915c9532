"""Host-side framing: CRC, round trips, every corrupted byte rejected, message decoding."""

from __future__ import annotations

import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robobk.hardware import Command, Error, Event, FrameDecoder, crc16, decode_message, encode_frame
from robobk.hardware.frames import Ack, EventMessage, Nak, encode_command
from robobk.hardware.protocol_gen import MAX_LEN, SYNC, Reply

payloads = st.binary(min_size=1, max_size=MAX_LEN - 5)


def test_crc_check_value():
    assert crc16(b"123456789") == 0x29B1
    assert crc16(b"") == 0xFFFF


@given(seq=st.integers(0, 255), payload=payloads)
def test_round_trip(seq, payload):
    assert list(FrameDecoder().feed(encode_frame(seq, payload))) == [(seq, payload)]


@given(seq=st.integers(0, 255), payload=payloads, data=st.data())
def test_a_corrupted_byte_is_always_rejected(seq, payload, data):
    f = bytearray(encode_frame(seq, payload))
    i = data.draw(st.integers(0, len(f) - 1))
    f[i] ^= data.draw(st.integers(1, 255))
    assert list(FrameDecoder().feed(bytes(f))) == []


@given(junk=st.binary(max_size=100), payload=payloads)
def test_resynchronises_after_junk(junk, payload):
    good = bytes([SYNC]) + encode_frame(3, payload)
    frames = list(FrameDecoder().feed(junk + good * 12))
    assert len(frames) >= 12 - (MAX_LEN + 13) // 7 - 1
    assert all(f == (3, payload) for f in frames)


def test_encoder_refuses_oversize_and_empty():
    with pytest.raises(ValueError):
        encode_frame(0, bytes(MAX_LEN - 4))
    with pytest.raises(ValueError):
        encode_frame(0, b"")


def test_encode_command_checks_arguments():
    assert encode_command(Command.HOME, 5) == bytes([Command.HOME, 5])
    with pytest.raises(ValueError):
        encode_command(Command.HOME)
    with pytest.raises(ValueError):
        encode_command(Command.MOVE, 1, 2, 3, 4, 70000)


def test_decode_messages():
    ack = decode_message(9, bytes([Reply.ACK, Command.GET_CONFIG]) + struct.pack("<i", -5))
    assert ack == Ack(9, Command.GET_CONFIG, {"value": -5})
    nak = decode_message(9, bytes([Reply.NAK, Command.MOVE, Error.NOT_HOMED]))
    assert nak == Nak(9, Command.MOVE, Error.NOT_HOMED)
    assert decode_message(1, bytes([Reply.NAK, 0, Error.CRC])).command is None
    ev = decode_message(2, bytes([Event.HOMED, 7]))
    assert ev == EventMessage(2, Event.HOMED, {"mask": 7})
    assert decode_message(2, bytes([Event.HOMED])) is None        # wrong length
    assert decode_message(2, bytes([0x7F, 1, 2])) is None          # unknown type
