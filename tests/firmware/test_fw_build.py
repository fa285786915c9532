"""The firmware builds with plain make, fits the Uno, and its host unit tests pass."""

from __future__ import annotations

import re
import subprocess

from robobk.hardware.sim import FIRMWARE_DIR, build_firmware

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


def test_sketch_opens_in_the_arduino_ide():
    ino = FIRMWARE_DIR / "robobk" / "robobk.ino"
    text = ino.read_text()
    assert "void setup()" in text and "void loop()" in text
    assert '#include "src/firmware.h"' in text   # the IDE compiles the sketch's src/ folder


def test_host_unit_tests_pass_under_sanitizers():
    r = subprocess.run(["make", "-s", "-C", str(FIRMWARE_DIR), "host-test"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Status: SUCCESS" in r.stdout
    m = re.search(r"test cases:\s+(\d+)\s+\|\s+(\d+) passed", r.stdout)
    assert m and int(m[1]) == int(m[2]) >= 10
