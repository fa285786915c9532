#!/usr/bin/env python3
"""Draw the arm's wiring diagram, ``docs/wiring.svg``, from the firmware's pin map.

The one source of the pins is ``firmware/robobk/src/pins.h`` (the macros the firmware is
compiled with): :func:`pin_map` reads each signal's port and bit there and names the Uno pin
(PORTD n = Dn, PORTB n = D(8 + n), PORTC n = An).  What the pins go to (the CNC Shield's
header, the driver, the switch, the amplifier) and the power and e-stop chain are the
drawing's own data, :data:`SIGNALS` and :data:`POWER`.  Every pin row of the SVG carries
``data-signal``, ``data-pin`` and ``data-avr`` attributes, which the test suite compares with
pins.h (tests/firmware/test_fw_wiring.py).

Usage::

    python scripts/wiring_svg.py          # write docs/wiring.svg
    python scripts/wiring_svg.py --check  # exit 1 when docs/wiring.svg is not what pins.h gives
"""

from __future__ import annotations

import argparse
import re
import sys
from html import escape
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PINS_H = ROOT / "firmware" / "robobk" / "src" / "pins.h"
SVG = ROOT / "docs" / "wiring.svg"

#: signal → (port macro, bit macro or (shift macro, offset)), what it wires to (the group
#: that draws it), and the CNC Shield's label.  In the drawing's order, top to bottom.
SIGNALS = [
    ("J1 step", "STEP_PORT", "STEP_X_BIT", "A4988 X", "X.STEP"),
    ("J1 dir", "DIR_PORT", "DIR_X_BIT", "A4988 X", "X.DIR"),
    ("J2 step", "STEP_PORT", "STEP_Y_BIT", "A4988 Y", "Y.STEP"),
    ("J2 dir", "DIR_PORT", "DIR_Y_BIT", "A4988 Y", "Y.DIR"),
    ("J3 step", "STEP_PORT", "STEP_Z_BIT", "A4988 Z", "Z.STEP"),
    ("J3 dir", "DIR_PORT", "DIR_Z_BIT", "A4988 Z", "Z.DIR"),
    ("drivers enable", "EN_PORT", "EN_BIT", "enable", "EN"),
    ("J1 limit", "LIMIT_PORT", ("LIMIT_SHIFT", 0), "limits", "X-/X+"),
    ("J2 limit", "LIMIT_PORT", ("LIMIT_SHIFT", 1), "limits", "Y-/Y+"),
    ("J3 limit", "LIMIT_PORT", ("LIMIT_SHIFT", 2), "limits", "Z-/Z+"),
    ("J4 IN1", "J4B_PORT", "J4B_IN1_BIT", "J4", "SpnEn"),
    ("J4 IN2", "J4B_PORT", "J4B_IN2_BIT", "J4", "SpnDir"),
    ("e-stop circuit", "IN_PORT", "ABORT_BIT", "e-stop", "Abort"),
    ("hold button", "IN_PORT", "HOLD_BIT", "buttons", "Hold"),
    ("resume button", "IN_PORT", "RESUME_BIT", "buttons", "Resume"),
    ("load cell DOUT", "HX_PORT", "HX_DOUT_BIT", "HX711", "CoolEn"),
    ("load cell PD_SCK", "HX_PORT", "HX_SCK_BIT", "HX711", "SDA"),
    ("contactor feedback", "IN_PORT", "POWER_BIT", "contactor", "SCL"),
]

#: each group: its box's lines of text (what the pins go to)
GROUPS = {
    "A4988 X": ["A4988 on X (1/4 step: MS2 only)", "→ J1 motor 42BYGH40, 0.8 A"],
    "A4988 Y": ["A4988 on Y (1/4 step: MS2 only)", "→ J2 motor 42BYGH47, 1.2 A"],
    "A4988 Z": ["A4988 on Z (1/4 step: MS2 only)", "→ J3 motor 42BYGH47, 1.0 A"],
    "enable": ["EN of the three A4988 (low = on)", "+ 74HC02 gates' B inputs; 10 kΩ to 5 V"],
    "limits": ["limit microswitches, NC contact to GND", "J1, J2, J3 (high = hit or wire cut)"],
    "J4": ["ULN2003 IN1, IN2; 74HC02 quad NOR:", "IN3 = NOR(D12, D8), IN4 = NOR(D13, D8)",
           "→ J4 motor 28BYJ-48 (12 V)"],
    "e-stop": ["e-stop contact 2 (NC) to GND", "(high = pressed or wire cut)"],
    "buttons": ["hold, resume: push buttons (NO)", "to GND (low = pressed)"],
    "HX711": ["HX711 (RATE high, 80 Hz), 5 V", "← bar load cell 1 kg under the spoon",
              "PD_SCK: 10 kΩ to GND"],
    "contactor": ["K1 auxiliary contact (NC) to GND", "(low = motor power off)"],
}

#: the power and e-stop chain, left to right (drawn under the pins)
POWER = [
    "230 V AC → 24 V DC supply, 6.3 A (LRS-150-24)",
    "fuse T6.3A",
    "K1 main contact (NO): switched 24 V",
    "CNC Shield VMOT (the A4988s); J2, J3 brakes (24 V)",
    "buck 24 → 12 V, on the switched 24 V → ULN2003 (J4)",
]
COIL = "K1 coil (24 V DC) through e-stop contact 1 (NC): pressing the e-stop drops K1"
USB = "Uno: USB to the host (5 V and serial 115200 8N1, D0/D1)"

_PORTS = {"PORTD": ("D", 0, "PD"), "PORTB": ("D", 8, "PB"), "PORTC": ("A", 0, "PC")}


def macros(text: str) -> dict[str, str]:
    """``#define NAME VALUE`` of a C header (comments removed), by name."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return {m.group(1): m.group(2).strip()
            for m in re.finditer(r"^\s*#define\s+(\w+)[ \t]+(.+?)\s*$", text, re.M)}


def _resolve(defs, name, seen=()):
    v = defs.get(name)
    if v is None:
        raise ValueError(f"pins.h: expected a #define {name}, found none")
    if v in defs and v not in seen:
        return _resolve(defs, v, seen + (name,))
    return v


def pin_map(text: str) -> dict[str, tuple[str, str]]:
    """signal → ``(Uno pin, AVR pin)``, e.g. ``"J1 step": ("D2", "PD2")``, from pins.h's text."""
    defs = macros(text)
    out = {}
    for signal, port, bit, _group, _shield in SIGNALS:
        p = _resolve(defs, port)
        if p not in _PORTS:
            raise ValueError(f"pins.h: {port}: expected PORTB, PORTC or PORTD, found {p}")
        if isinstance(bit, tuple):
            n = int(_resolve(defs, bit[0]), 0) + bit[1]
        else:
            n = int(_resolve(defs, bit), 0)
        letter, base, avr = _PORTS[p]
        out[signal] = (f"{letter}{base + n}", f"{avr}{n}")
    return out


def svg(pins: dict[str, tuple[str, str]]) -> str:
    """The diagram (an SVG document) for ``pins`` (signal → (Uno pin, AVR pin))."""
    row, top, x_uno, w_uno, x_grp, w_grp = 32, 80, 20, 300, 400, 380
    n = len(SIGNALS)
    h_pins = top + n * row + 10
    width = x_grp + w_grp + 20
    height = h_pins + 180
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
         f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
         "<title>RoboBK wiring: Arduino Uno + CNC Shield V3 (from firmware/robobk/src/pins.h)</title>",
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="20" y="24" font-size="16" font-weight="bold">RoboBK wiring '
         '(drawn from firmware/robobk/src/pins.h by scripts/wiring_svg.py)</text>',
         f'<rect x="{x_uno}" y="{top - 30}" width="{w_uno}" height="{n * row + 36}" rx="6" '
         'fill="#e8f0fb" stroke="#2a5599"/>',
         f'<text x="{x_uno + 10}" y="{top - 14}" font-weight="bold">Arduino Uno (ATmega328P) + CNC Shield V3</text>',
         f'<text x="{x_uno + 10}" y="{top}" font-size="10" fill="#555">Uno pin (AVR)  shield header  signal</text>']
    spans: dict[str, list[int]] = {}
    for k, (signal, _port, _bit, group, shield) in enumerate(SIGNALS):
        y = top + 22 + k * row
        pin, avr = pins[signal]
        spans.setdefault(group, []).append(y)
        o.append(f'<g class="pin" data-signal="{escape(signal)}" data-pin="{pin}" data-avr="{avr}">'
                 f'<text x="{x_uno + 10}" y="{y + 4}" font-family="monospace" font-weight="bold">'
                 f'{pin:<4}</text><text x="{x_uno + 50}" y="{y + 4}" font-family="monospace" '
                 f'fill="#555">({avr})</text><text x="{x_uno + 105}" y="{y + 4}" fill="#555">'
                 f'{escape(shield)}</text><text x="{x_uno + 170}" y="{y + 4}">{escape(signal)}</text>'
                 f'<circle cx="{x_uno + w_uno}" cy="{y}" r="3" fill="#2a5599"/>'
                 f'<line x1="{x_uno + w_uno}" y1="{y}" x2="{x_grp}" y2="{y}" stroke="#2a5599"/></g>')
    for group, ys in spans.items():
        lines = GROUPS[group]
        y0 = min(ys) - row // 2 + 2
        h = max(ys) - min(ys) + row - 4
        o.append(f'<g class="part" data-group="{escape(group)}"><rect x="{x_grp}" y="{y0}" '
                 f'width="{w_grp}" height="{h}" rx="4" fill="#fdf6e3" stroke="#8a6d3b"/>')
        for i, text in enumerate(lines):
            o.append(f'<text x="{x_grp + 8}" y="{y0 + 12 + i * 13}" font-size="11">{escape(text)}</text>')
        o.append("</g>")
    # the power chain: boxes left to right, arrows between, the coil and the USB under it
    y = h_pins + 40
    o.append(f'<text x="20" y="{y - 12}" font-weight="bold">Motor power and the e-stop '
             '(firmware/README.md, "The e-stop cuts motor power")</text>')
    bw, gap = (width - 40 - 4 * 14) // len(POWER), 14
    for i, text in enumerate(POWER):
        x = 20 + i * (bw + gap)
        words, lines, cur = text.split(), [], ""
        for w in words:                      # wrap at the box's width (about 6.3 px a letter)
            if cur and len(cur) + 1 + len(w) > bw // 6.3:
                lines.append(cur)
                cur = w
            else:
                cur = f"{cur} {w}".strip()
        lines.append(cur)
        o.append(f'<g class="power"><rect x="{x}" y="{y}" width="{bw}" height="64" rx="4" '
                 'fill="#fbeaea" stroke="#a33"/>')
        for j, t in enumerate(lines):
            o.append(f'<text x="{x + 6}" y="{y + 16 + j * 13}" font-size="11">{escape(t)}</text>')
        o.append("</g>")
        if i:
            o.append(f'<line x1="{x - gap}" y1="{y + 32}" x2="{x}" y2="{y + 32}" stroke="#a33" '
                     'stroke-width="2"/>')
    o.append(f'<text x="20" y="{y + 90}" font-size="11">{escape(COIL)}</text>')
    o.append(f'<text x="20" y="{y + 108}" font-size="11">{escape(USB)}</text>')
    o.append(f'<text x="20" y="{y + 126}" font-size="11">Inputs use the AVR\'s internal pull-ups; '
             'NC = normally closed, NO = normally open; all grounds common.</text>')
    o.append("</svg>")
    return "\n".join(o) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare, write nothing")
    args = ap.parse_args(argv)
    text = svg(pin_map(PINS_H.read_text(encoding="utf-8")))
    if args.check:
        if not SVG.is_file() or SVG.read_text(encoding="utf-8") != text:
            print(f"{SVG.relative_to(ROOT)} is not what {PINS_H.relative_to(ROOT)} gives: "
                  "run python scripts/wiring_svg.py", file=sys.stderr)
            return 1
        return 0
    SVG.write_text(text, encoding="utf-8")
    print(f"wrote {SVG.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
