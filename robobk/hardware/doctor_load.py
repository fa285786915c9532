"""The doctor's load cell step: tare the empty spoon, scale with a known mass.

The firmware reports the cell's force in mN through its current LOAD_TARE (counts) and
LOAD_SCALE (counts per N), so each reading gives back the amplifier's counts:
``counts = tare + mN * scale / 1000``.  With the spoon empty the median of a few samples is
the new tare (repeated while the reading is clipped at the protocol's ±32.767 N); with the
calibration mass in the bowl the reading's ratio to the mass's weight corrects the scale.
Both go to the firmware (SET_CONFIG, then the doctor's SAVE_CONFIG stores them in EEPROM with
the rest), and a last reading of the mass checks them.  No samples at all (load_seq frozen)
is a failed check: a dead or unwired amplifier.

:class:`~robobk.hardware.doctor.SimMaker` performs the steps on the simulated arm, whose
emulated bridge has its own offset and sensitivity, so the test sees them measured.
"""

from __future__ import annotations

import time

from .protocol_gen import CONFIG_RANGE, LOADCELL_HZ, Command, Config

__all__ = ["calibrate_load_cell", "CLIP_MN", "G"]

G = 9.80665
CLIP_MN = 32767
#: samples averaged (median) for each reading
SAMPLES = 8


def _reading(link, n=SAMPLES, timeout=5.0):
    """The median load_mn of ``n`` fresh samples, or None when none arrive (dead cell)."""
    vals, seq = [], None
    deadline = time.monotonic() + timeout
    stalled = 0
    while len(vals) < n and time.monotonic() < deadline:
        st = link.command(Command.STATUS)
        if st["load_seq"] != seq:
            if seq is not None:
                vals.append(st["load_mn"])
            seq, stalled = st["load_seq"], 0
        else:
            stalled += 1
            if stalled > 20:            # 20 polls (>= 0.25 s) without a sample
                return None
        if link.sim_clock is not None:
            link.sim_clock.grant(1.0 / LOADCELL_HZ / 2)
        time.sleep(0.005)
    return sorted(vals)[len(vals) // 2] if vals else None


def calibrate_load_cell(link, maker, report, mass_g: float, timeout: float) -> bool:
    """Tare and scale the spoon's cell (see the module notes); checks go to ``report``."""
    get = lambda p: link.command(Command.GET_CONFIG, p, 0)["value"]  # noqa: E731
    tare, scale = get(Config.LOAD_TARE), get(Config.LOAD_SCALE)
    maker.act("load:empty", "take everything off the spoon (nothing touching it)")
    for _ in range(4):
        mn = _reading(link)
        if mn is None:
            report.check("load cell", False, "no samples from the HX711 (load_seq does not "
                         "change): check its wiring to A3/A4 and its power")
            return False
        tare = int(round(tare + mn * scale / 1000))
        lo, hi = CONFIG_RANGE[Config.LOAD_TARE]
        tare = max(lo, min(hi, tare))
        link.command(Command.SET_CONFIG, Config.LOAD_TARE, 0, tare)
        if abs(mn) < CLIP_MN:
            break
    report.check("load cell tare", True, f"LOAD_TARE {tare} counts (the empty spoon)")
    maker.act(f"load:mass:{mass_g:g}", f"put the {mass_g:g} g calibration mass in the spoon bowl")
    mn = _reading(link)
    weight_mn = mass_g / 1000 * G * 1000
    lo, hi = CONFIG_RANGE[Config.LOAD_SCALE]
    new = None if mn is None or mn <= 0 else int(round(scale * mn / weight_mn))
    if new is None or not lo <= new <= hi:
        report.check("load cell scale", False,
                     f"the {mass_g:g} g mass read {mn} mN: expected a positive reading giving "
                     f"{lo}..{hi} counts/N (is the cell mounted the right way up?)")
        maker.act("load:empty", "take the mass off the spoon")
        return False
    link.command(Command.SET_CONFIG, Config.LOAD_SCALE, 0, new)
    check = _reading(link)
    ok = check is not None and abs(check - weight_mn) <= 0.02 * weight_mn + 2
    report.check("load cell scale", ok, f"LOAD_SCALE {new} counts/N; the {mass_g:g} g mass "
                 f"now reads {check} mN (its weight {weight_mn:.0f} mN)")
    maker.act("load:empty", "take the mass off the spoon")
    report.measured["load_tare"], report.measured["load_scale"] = tare, new
    return ok
