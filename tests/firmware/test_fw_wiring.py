"""docs/wiring.svg is drawn from the firmware's pin map (scripts/wiring_svg.py reads
firmware/robobk/src/pins.h): the committed drawing is what pins.h gives, each pin row names
the pin the firmware drives, the hand-written table of firmware/README.md agrees, and the
parts the drawing wires are in the build guide's bill of materials."""

from __future__ import annotations

import importlib.util
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("wiring_svg", ROOT / "scripts" / "wiring_svg.py")
wiring = importlib.util.module_from_spec(spec)
spec.loader.exec_module(wiring)
PINS = (ROOT / "firmware" / "robobk" / "src" / "pins.h").read_text(encoding="utf-8")
NS = "{http://www.w3.org/2000/svg}"


def _rows(text):
    root = ET.fromstring(text)
    return {g.get("data-signal"): (g.get("data-pin"), g.get("data-avr"))
            for g in root.iter(f"{NS}g") if g.get("class") == "pin"}


def test_the_committed_diagram_is_what_pins_h_gives():
    assert wiring.main(["--check"]) == 0, "run python scripts/wiring_svg.py"


def test_every_pin_in_the_diagram_is_the_firmwares():
    rows = _rows((ROOT / "docs" / "wiring.svg").read_text(encoding="utf-8"))
    # read independently of the generator: the AVR bit of each macro the firmware uses
    d = wiring.macros(PINS)
    expect = {"J1 step": ("D", int(d["STEP_X_BIT"])), "J2 step": ("D", int(d["STEP_Y_BIT"])),
              "J3 step": ("D", int(d["STEP_Z_BIT"])), "J1 dir": ("D", int(d["DIR_X_BIT"])),
              "J2 dir": ("D", int(d["DIR_Y_BIT"])), "J3 dir": ("D", int(d["DIR_Z_BIT"])),
              "drivers enable": ("B", int(d["EN_BIT"])),
              **{f"J{k + 1} limit": ("B", int(d["LIMIT_SHIFT"]) + k) for k in range(3)},
              "J4 IN1": ("B", int(d["J4B_IN1_BIT"])), "J4 IN2": ("B", int(d["J4B_IN2_BIT"])),
              "e-stop circuit": ("C", int(d["ABORT_BIT"])), "hold button": ("C", int(d["HOLD_BIT"])),
              "resume button": ("C", int(d["RESUME_BIT"])),
              "load cell DOUT": ("C", int(d["HX_DOUT_BIT"])),
              "load cell PD_SCK": ("C", int(d["HX_SCK_BIT"])),
              "contactor feedback": ("C", int(d["POWER_BIT"]))}
    # the ports those bits are written on, as the firmware's sources use them
    assert d["STEP_PORT"] == "PORTD" and d["EN_PORT"] == d["LIMIT_PORT"] == "PORTB"
    assert d["IN_PORT"] == d["HX_PORT"] == "PORTC"
    assert "J4B_MASK" in (ROOT / "firmware/robobk/src/stepper.cpp").read_text() and \
        "PORTB = (uint8_t)((PORTB & ~J4B_MASK)" in (ROOT / "firmware/robobk/src/stepper.cpp").read_text()
    uno = {"D": lambda n: f"D{n}", "B": lambda n: f"D{8 + n}", "C": lambda n: f"A{n}"}
    want = {s: (uno[p](n), f"P{p}{n}") for s, (p, n) in expect.items()}
    assert rows == want
    assert len({pin for pin, _ in rows.values()}) == len(rows)       # no pin used twice


def test_the_readme_table_agrees_with_pins_h():
    pins = wiring.pin_map(PINS)
    text = (ROOT / "firmware" / "README.md").read_text(encoding="utf-8")
    table = {}
    for m in re.finditer(r"^\| ([^|]+?) \| ([AD]\d+(?: / [AD]\d+)?) \|", text, re.M):
        table[m.group(1).strip()] = m.group(2).split(" / ")
    for k in (1, 2, 3):
        assert table[f"J{k} step / dir"] == [pins[f"J{k} step"][0], pins[f"J{k} dir"][0]]
        assert table[f"J{k} limit"] == [pins[f"J{k} limit"][0]]
    for name in ("drivers enable", "e-stop circuit", "hold button", "resume button", "J4 IN1",
                 "J4 IN2", "load cell DOUT", "load cell PD_SCK", "contactor feedback"):
        assert table[name] == [pins[name][0]], name


def test_a_moved_pin_moves_the_drawing():
    moved = PINS.replace("#define HOLD_BIT    1", "#define HOLD_BIT    3")
    assert moved != PINS
    pins = wiring.pin_map(moved)
    assert pins["hold button"] == ("A3", "PC3")
    assert _rows(wiring.svg(pins))["hold button"] == ("A3", "PC3")
    with pytest.raises(ValueError, match="HX_SCK_BIT"):
        wiring.pin_map(PINS.replace("#define HX_SCK_BIT", "#define HX_SCK_BYTE"))


def test_the_parts_it_wires_are_in_the_bill_of_materials():
    bom = (ROOT / "docs" / "build.md").read_text(encoding="utf-8").split("## A motor per joint")[0]
    for part in ("A4988", "42BYGH40", "42BYGH47", "28BYJ-48", "ULN2003", "74HC02", "HX711",
                 "load cell", "limit microswitch", "e-stop", "push button", "aux NC contact",
                 "LRS-150-24", "T6.3A", "buck converter", "brake"):
        assert part.lower() in bom.lower(), part
