"""The firmware builds with plain make, fits the Uno, and its host unit tests pass."""

from __future__ import annotations

import re
import subprocess

from robobk.hardware.sim import FIRMWARE_DIR, build_firmware, run_make

FLASH = 32 * 1024 - 512      # minus the Optiboot bootloader
RAM = 2048


def test_make_builds_and_fits_the_uno():
    build = build_firmware("all")
    assert (build / "robobk.hex").exists()
    out = subprocess.run(["avr-size", "-A", str(build / "robobk.elf")], capture_output=True,
                         text=True, check=True).stdout
    sec = {m[0]: int(m[1]) for m in re.findall(r"^\.(\w+)\s+(\d+)", out, re.M)}
    flash = sec["text"] + sec.get("data", 0)
    static_ram = sec.get("data", 0) + sec.get("bss", 0)
    assert flash < FLASH
    assert static_ram < RAM - 512, "leave at least 512 bytes of stack"
    # firmware/README.md states what avr-size says, so it cannot go stale
    readme = (FIRMWARE_DIR / "README.md").read_text()
    m = re.search(r"\*\*(\d+) B flash of\s+32768 \(([\d.]+) %\), (\d+) B static RAM of 2048\*\*", readme)
    assert m, "firmware/README.md: expected '**N B flash of 32768 (P %), M B static RAM of 2048**'"
    assert (int(m[1]), float(m[2]), int(m[3])) == (flash, round(100 * flash / 32768, 1), static_ram), (
        f"firmware/README.md says {m[0]}; avr-size: {flash} B flash, {static_ram} B static RAM")


def test_make_flash_writes_the_image_with_avrdude(monkeypatch):
    """``make -C firmware flash PORT=...`` runs avrdude on the bootloader, keeping the EEPROM
    (``-D``); without PORT it refuses (exit 2) before running anything."""
    build_firmware("all")
    monkeypatch.setenv("AVRDUDE", "echo avrdude")
    monkeypatch.delenv("PORT", raising=False)
    r = run_make("flash")
    assert r.returncode != 0 and "expected PORT=/dev/ttyACM0" in r.stderr, r
    monkeypatch.setenv("PORT", "/dev/ttyROBOBK-UNO")
    r = run_make("flash")
    assert r.returncode == 0, r.stderr
    assert ("avrdude -p m328p -c arduino -P /dev/ttyROBOBK-UNO -b 115200 -D "
            "-U flash:w:build/robobk.hex:i") in r.stdout, r.stdout


def test_sketch_opens_in_the_arduino_ide():
    ino = FIRMWARE_DIR / "robobk" / "robobk.ino"
    text = ino.read_text()
    assert "void setup()" in text and "void loop()" in text
    assert '#include "src/firmware.h"' in text   # the IDE compiles the sketch's src/ folder


def test_host_unit_tests_pass_under_sanitizers():
    r = run_make("host-test")    # under the build lock: other workers build the AVR image
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Status: SUCCESS" in r.stdout
    m = re.search(r"test cases:\s+(\d+)\s+\|\s+(\d+) passed", r.stdout)
    assert m and int(m[1]) == int(m[2]) >= 10


def test_the_arduino_core_build_runs_the_same_firmware():
    """Built as the Arduino IDE builds the sketch (core archive, core main), it still works."""
    from robobk.hardware import Command, Event

    from .fil_helpers import sim_link
    from robobk.hardware.sim import SimFirmware

    build = build_firmware("arduino")
    elf = build / "arduino" / "robobk.elf"
    assert elf.exists()
    with SimFirmware(limit_at={0: -20, 1: -20, 2: -20}, elf=elf) as sim:
        with sim_link(sim, timeout=0.3) as link:
            assert link.command(Command.PING)["tick_hz"] == 25000
            link.command(Command.ENABLE)
            link.command(Command.HOME, 0x0F)
            link.wait_event(Event.HOMED, timeout=20)
            before = sim.status().pos
            link.command(Command.MOVE, 300, 200, 100, 50, 0)
            link.wait_event(Event.MOVE_DONE, timeout=20)
            after = sim.status().pos
    assert [a - b for a, b in zip(after, before)] == [300 - 40, 200 - 40, 100 - 40, 50]
