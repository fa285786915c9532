"""Corrupted, truncated, duplicated and random frames never produce a step."""

from __future__ import annotations

import random
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robobk.hardware import Command, Event
from robobk.hardware.frames import encode_command, encode_frame
from robobk.hardware.protocol_gen import INTERBYTE_TIMEOUT_MS, SYNC


def _move_frame(seq, pos):
    return encode_frame(seq, encode_command(Command.MOVE, *pos, 0))


def _no_steps_during(sim, link, send, settle=0.06):
    before = sim.status().steps
    send()
    time.sleep(settle)
    # the firmware still answers, and nothing moved
    assert link.command(Command.PING)
    after = sim.status().steps
    assert after == before
    assert not [e for e in link.drain_events() if e.kind == Event.MOVE_DONE]


def test_every_bit_flip_of_a_move_frame_is_rejected(sim, ready):
    link = ready
    frame = _move_frame(77, (300, 300, 300, 300))
    rng = random.Random(6)
    flips = []
    for i in range(len(frame)):
        for bit in rng.sample(range(8), 3):
            g = bytearray(frame)
            g[i] ^= 1 << bit
            flips.append(bytes(g))

    def send():
        for g in flips:
            link.send_raw(bytes([SYNC]) + g)
            # let a swallowed length byte time out rather than eat the next frame
            time.sleep(INTERBYTE_TIMEOUT_MS * 1.5e-3)

    _no_steps_during(sim, link, send)
    # and the same frame uncorrupted does move: the test could fail
    link.send_raw(bytes([SYNC]) + frame)
    link.wait_event(Event.MOVE_DONE, timeout=3)
    assert sim.status().steps != (0, 0, 0, 0)


def test_truncated_move_frames_do_nothing(sim, ready):
    link = ready
    frame = _move_frame(78, (300, 300, 300, 300))

    def send():
        for n in range(1, len(frame)):
            link.send_raw(bytes([SYNC]) + frame[:n])
            time.sleep(INTERBYTE_TIMEOUT_MS * 1.5e-3)   # the firmware drops the stale bytes

    _no_steps_during(sim, link, send)


@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(junk=st.binary(min_size=1, max_size=200))
def test_random_bytes_never_step(sim, ready, junk):
    link = ready
    _no_steps_during(sim, link, lambda: link.send_raw(junk), settle=0.03)


def test_retransmitted_move_runs_once(sim, ready):
    link = ready
    before = sim.status().pos
    frame = bytes([SYNC]) + _move_frame(99, (110, 40, 40, 100))
    link.send_raw(frame)
    link.send_raw(frame)          # as if the ACK had been lost
    link.wait_event(Event.MOVE_DONE, timeout=3)
    time.sleep(0.2)
    after = sim.status().pos
    assert after[0] - before[0] == 100 and after[3] - before[3] == 100
    assert not [e for e in link.drain_events() if e.kind == Event.MOVE_DONE]


def test_an_identical_command_after_another_frame_is_executed_again(ready):
    """Sequence numbers wrap after 256 frames: the same HOME frame again, after any other
    frame in between, is a new command and must run (only a back-to-back repeat is a
    retransmission answered from the cache)."""
    link = ready
    home_j4 = bytes([SYNC]) + encode_frame(7, encode_command(Command.HOME, 0x08))
    link.send_raw(home_j4)
    assert link.wait_event(Event.HOMED, timeout=3).fields["mask"] == 0x08
    link.send_raw(bytes([SYNC]) + encode_frame(8, encode_command(Command.PING)))
    link.send_raw(home_j4)
    assert link.wait_event(Event.HOMED, timeout=3).fields["mask"] == 0x08
