"""Host-side framing: CRC, COBS round trips, every corrupted byte rejected, random streams in
which every good frame is found, the inter-byte timeout, message decoding."""

from __future__ import annotations

import random
import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robobk.hardware import Command, Error, Event, FrameDecoder, crc16, decode_message, encode_frame
from robobk.hardware.frames import (HOST_INTERBYTE_TIMEOUT_S, Ack, EventMessage, Nak,
                                    encode_command, enum_name)
from robobk.hardware.protocol_gen import (DELIMITER, INTERBYTE_TIMEOUT_MS, MAX_PAYLOAD, MAX_WIRE,
                                          Alarm, Reply)

payloads = st.binary(min_size=1, max_size=MAX_PAYLOAD)


def test_crc_check_value():
    assert crc16(b"123456789") == 0x29B1
    assert crc16(b"") == 0xFFFF


@given(seq=st.integers(0, 255), payload=payloads)
def test_round_trip_and_no_zero_inside(seq, payload):
    f = encode_frame(seq, payload)
    assert f[0] == f[-1] == DELIMITER and DELIMITER not in f[1:-1]
    assert len(f) <= MAX_WIRE
    assert list(FrameDecoder().feed(f)) == [(seq, payload)]


@given(seq=st.integers(0, 255), payload=payloads, data=st.data())
def test_a_corrupted_byte_is_always_rejected(seq, payload, data):
    f = bytearray(encode_frame(seq, payload))
    i = data.draw(st.integers(1, len(f) - 2))
    f[i] ^= data.draw(st.integers(1, 255))
    assert list(FrameDecoder().feed(bytes(f))) == []


def test_random_streams_every_good_frame_between_garbage_is_decoded():
    """20,000 streams of 12 good frames with garbage (and a truncated frame) between: every
    good frame is decoded, and random garbage passes only as often as a 16-bit CRC lets it
    (1 in 65,536 candidates).  (With the earlier length-and-SYNC framing, 24 of these streams
    decoded none of their frames.)"""
    rng = random.Random(7)
    lost = wrong = candidates = 0
    for _ in range(20000):
        payload = rng.randbytes(rng.randint(1, MAX_PAYLOAD))
        seq = rng.randrange(256)
        good = encode_frame(seq, payload)
        cut = encode_frame(rng.randrange(256), bytes([Command.STATUS, rng.randrange(256)]))
        stream = bytearray(rng.randbytes(rng.randrange(80)))
        stream += cut[:rng.randint(1, len(cut) - 2)]
        for _ in range(12):
            stream += rng.randbytes(rng.randrange(30)) + good
        found = list(FrameDecoder().feed(bytes(stream), now=0.0))
        candidates += sum(len(c) >= 5 for c in bytes(stream).split(bytes([DELIMITER])))
        ok = sum(f == (seq, payload) for f in found)
        lost += max(0, 12 - ok)
        wrong += len(found) - ok
    assert lost == 0
    assert wrong <= 3 * (candidates - 12 * 20000) / 65536 + 2


@pytest.mark.parametrize("t", [INTERBYTE_TIMEOUT_MS / 1000, HOST_INTERBYTE_TIMEOUT_S])
def test_a_truncated_frame_is_dropped_after_the_interbyte_timeout(t):
    d = FrameDecoder(interbyte_timeout=t)
    good = encode_frame(5, bytes([Command.PING]))
    # a frame cut before its delimiter, then silence, then the next frame's bytes *without*
    # their leading delimiter: only the timeout separates them
    assert list(d.feed(good[:-3], now=0.0)) == []
    assert list(d.feed(good[1:], now=2 * t)) == [(5, bytes([Command.PING]))]
    assert d.timeouts == 1
    # within the timeout the bytes belong together (and fail the CRC)
    d2 = FrameDecoder(interbyte_timeout=t)
    assert list(d2.feed(good[:-3], now=0.0)) == []
    assert list(d2.feed(good[1:], now=t / 4)) == []


def test_an_overlong_frame_is_dropped_and_the_next_one_read():
    d = FrameDecoder()
    good = encode_frame(9, bytes([Command.STATUS]))
    out = list(d.feed(bytes([1]) * (3 * MAX_WIRE) + good, now=0.0))
    assert out == [(9, bytes([Command.STATUS]))] and d.frame_errors == 1


def test_encoder_refuses_oversize_and_empty():
    with pytest.raises(ValueError):
        encode_frame(0, bytes(MAX_PAYLOAD + 1))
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
    ev = decode_message(2, bytes([Event.FAULT, 7]))
    assert ev == EventMessage(2, Event.FAULT, {"code": 7})
    assert decode_message(2, bytes([Event.FAULT])) is None          # wrong length
    assert decode_message(2, bytes([0x7F, 1, 2])) is None          # unknown type


def test_codes_this_host_does_not_know_are_kept_not_crashed_on():
    nak = decode_message(3, bytes([Reply.NAK, Command.MOVE, 200]))
    assert nak == Nak(3, Command.MOVE, 200)
    assert enum_name(Alarm, 153) == "UNKNOWN_153" and enum_name(Alarm, 1) == "ESTOP_PIN"


def _sealed(body: bytes) -> bytes:
    """``body`` (len, seq, payload) with a CRC that matches it, framed: only the length byte
    can tell such a frame is wrong."""
    from cobs import cobs

    c = crc16(body)
    return bytes([DELIMITER]) + cobs.encode(body + bytes([c >> 8, c & 0xFF])) + bytes([DELIMITER])


@pytest.mark.parametrize("delta", [-3, -1, 1, 4, 200])
def test_a_frame_whose_length_byte_disagrees_is_refused_though_its_crc_holds(delta):
    payload = bytes([Command.MOVE]) + bytes(range(1, 19))
    good = _sealed(bytes([len(payload), 9]) + payload)
    assert list(FrameDecoder().feed(good)) == [(9, payload)]
    dec = FrameDecoder()
    bad = _sealed(bytes([(len(payload) + delta) % 256, 9]) + payload)
    assert list(dec.feed(bad)) == []
    assert (dec.frame_errors, dec.crc_errors) == (1, 0)
    # the decoder goes on: the next good frame is read
    assert list(dec.feed(good)) == [(9, payload)]

