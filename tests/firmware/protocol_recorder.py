"""``recorder://``: a pyserial URL handler that records whether the port was opened or written.

Registered by ``tests/firmware/test_fw_prerun_checks.py`` (``serial.protocol_handler_packages``);
it behaves as ``loop://`` (our own bytes come back), so a command that reaches it fails its
handshake; what matters is :data:`OPENED` and :data:`WRITTEN`.
"""

from __future__ import annotations

from serial.urlhandler.protocol_loop import Serial as _Loop

#: every recorder port opened, and the bytes written to any of them
OPENED: list[str] = []
WRITTEN = bytearray()


class Serial(_Loop):
    def open(self):
        OPENED.append(self.portstr)
        super().open()

    def from_url(self, url):
        return super().from_url("loop://")

    def write(self, data):
        WRITTEN.extend(bytes(data))
        return super().write(data)


def reset() -> None:
    OPENED.clear()
    WRITTEN.clear()
