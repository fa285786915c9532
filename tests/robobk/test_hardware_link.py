"""The pyserial link without firmware: URLs, port errors, retransmission timeouts."""

from __future__ import annotations

import os
import select
import socket
import threading
import time

import pytest

from robobk.cli import main as cli_main
from robobk.hardware import (Command, FrameDecoder, Link, LinkTimeout, PortBusy, PortNotFound,
                             encode_frame, open_port)
from robobk.hardware.frames import encode_command
import struct

from robobk.hardware.protocol_gen import (DELIMITER, FIRMWARE_VERSION, PROTOCOL_HASH, PROTOCOL_VERSION, REPLY_FORMAT,
                                          STEP_TICK_HZ)

#: what a firmware answers to PING
PING_REPLY = bytes([0x40, Command.PING]) + struct.pack(
    REPLY_FORMAT[Command.PING], PROTOCOL_VERSION, FIRMWARE_VERSION, STEP_TICK_HZ, PROTOCOL_HASH)

PATIENCE_S = 30.0     # an upper bound on waiting for an event, never a timing assertion


def wait_until(cond, what):
    """Wait for ``cond()`` (an event), failing only after :data:`PATIENCE_S`."""
    deadline = time.monotonic() + PATIENCE_S
    while not cond():
        assert time.monotonic() < deadline, f"expected {what} within {PATIENCE_S} s"
        time.sleep(0.005)


def read_frames(fd, n):
    """Read from ``fd`` until ``n`` frames are decoded, then whatever else is already there."""
    dec, frames, deadline = FrameDecoder(), [], time.monotonic() + PATIENCE_S
    while len(frames) < n:
        left = deadline - time.monotonic()
        assert left > 0, f"expected {n} frames within {PATIENCE_S} s, found {len(frames)}"
        if select.select([fd], [], [], left)[0]:
            frames += dec.feed(os.read(fd, 4096))
    while select.select([fd], [], [], 0)[0]:
        frames += dec.feed(os.read(fd, 4096))
    return frames


def test_missing_port_is_a_clear_error():
    with pytest.raises(PortNotFound) as e:
        open_port("/dev/ttyROBOBK-does-not-exist")
    assert "expected an existing port" in str(e.value)


def test_busy_port_is_a_clear_error():
    master, slave = os.openpty()
    name = os.ttyname(slave)
    try:
        first = open_port(name)
        try:
            with pytest.raises(PortBusy) as e:
                open_port(name)
            assert "held by another program" in str(e.value)
        finally:
            first.close()
    finally:
        os.close(master)
        os.close(slave)


def test_loop_url_carries_frames():
    with Link("loop://", heartbeat=None, handshake=False, reconnect=False) as link:
        link.send_raw(b"")   # opens fine; our own frames come back and are not replies
        with pytest.raises(LinkTimeout):
            link.timeout, link.retries = 0.02, 1
            link.command(Command.PING)
        assert link.stats["retransmits"] == 1


def test_silent_peer_times_out_after_retries():
    master, slave = os.openpty()
    try:
        link = Link(os.ttyname(slave), heartbeat=None, handshake=False, timeout=0.02,
                    retries=3, reconnect=False)
        with pytest.raises(LinkTimeout) as e:
            link.command(Command.STATUS)
        assert "after 4 tries" in str(e.value)
        # the peer saw the same frame four times, same seq (a retransmission)
        frames = read_frames(master, 4)
        assert len(frames) == 4 and len({f for f in frames}) == 1
        link.close()
    finally:
        os.close(master)
        os.close(slave)


def test_socket_url_with_a_peer_that_answers():
    """A tiny peer over TCP answering PING proves socket:// works end to end."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(1)
    port = srv.getsockname()[1]

    def peer():
        conn, _ = srv.accept()
        dec = FrameDecoder()
        with conn:
            while True:
                data = conn.recv(256)
                if not data:
                    return
                for seq, payload in dec.feed(data):
                    if payload[:1] == bytes([Command.PING]):
                        conn.sendall(encode_frame(seq, PING_REPLY))

    t = threading.Thread(target=peer, daemon=True)
    t.start()
    with Link(f"socket://127.0.0.1:{port}", heartbeat=None) as link:
        assert link.command(Command.PING)["tick_hz"] == 25000
    srv.close()


def test_cli_run_reports_a_missing_port(capsys, tmp_path):
    from tests.measured import measured_hardware_file

    rc = cli_main(["run", "--port", "/dev/ttyROBOBK-nope", "--no-twin", "--hardware",
                   measured_hardware_file(tmp_path)])
    assert rc == 2
    err = capsys.readouterr().err
    assert "expected an existing port" in err and "Traceback" not in err


def test_frames_written_start_with_a_delimiter():
    master, slave = os.openpty()
    try:
        port = open_port(os.ttyname(slave))
        port.write(encode_frame(1, encode_command(Command.PING)))
        assert select.select([master], [], [], PATIENCE_S)[0], "expected bytes on the port"
        assert os.read(master, 64)[:1] == bytes([DELIMITER])
        port.close()
    finally:
        os.close(master)
        os.close(slave)


def test_link_reconnects_when_the_port_drops():
    """A TCP peer that drops the connection: the link reopens the URL and carries on."""
    srv = socket.socket()
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(2)
    port = srv.getsockname()[1]
    served = []

    def serve(conn, max_pings):
        dec = FrameDecoder()
        with conn:
            while len(served) < max_pings:
                data = conn.recv(256)
                if not data:
                    return
                for seq, payload in dec.feed(data):
                    if payload[:1] == bytes([Command.PING]):
                        served.append(seq)
                        conn.sendall(encode_frame(seq, PING_REPLY))

    def peer():
        conn, _ = srv.accept()
        serve(conn, 1)              # answer the handshake, then hang up
        conn2, _ = srv.accept()
        serve(conn2, 10)

    threading.Thread(target=peer, daemon=True).start()
    with Link(f"socket://127.0.0.1:{port}", heartbeat=None, timeout=0.2) as link:
        wait_until(lambda: link.stats["reconnects"] >= 1, "a reconnection")
        assert link.command(Command.PING)["protocol"] == PROTOCOL_VERSION
    srv.close()


def test_stopping_the_heartbeat_mid_ping_leaves_one_quiet_link():
    """stop_heartbeat() while a heartbeat PING is retrying against a silent peer: when it
    returns the heartbeat thread is gone (no heartbeat frame can follow), and a restarted
    heartbeat is the only one."""
    def beats():
        return [t for t in threading.enumerate() if t.name == "robobk-link-hb" and t.is_alive()]

    master, slave = os.openpty()
    try:
        link = Link(os.ttyname(slave), heartbeat=None, handshake=False, timeout=0.25,
                    retries=6, reconnect=False)
        try:
            link.start_heartbeat(0.05)
            read_frames(master, 1)                 # a PING is out; the silent peer never answers
            link.stop_heartbeat()
            assert beats() == []                   # the PING in flight ended with the thread
            sent = link.stats["sent"]
            assert len(read_frames(master, 0)) <= sent      # drain what the PING retried
            link.start_heartbeat(0.05)
            read_frames(master, 1)                 # the new heartbeat beats
            # the frame can reach the pty before the writer has counted it
            wait_until(lambda: link.stats["sent"] > sent, "the new PING to be counted as sent")
            assert len(beats()) == 1
        finally:
            link.close()
        assert beats() == []
    finally:
        os.close(master)
        os.close(slave)
