"""Bring-up checks of a RoboBK arm before anyone sits in front of it (``robobk doctor``).

:func:`run_doctor` talks to the firmware over a :class:`~robobk.hardware.link.Link` and
asks a *maker* — the person at the bench — to act: press the e-stop, each limit switch,
the hold and resume buttons, put the arm in its home pose, confirm that a joint moved by
the angle the arm file predicts.  :class:`TerminalMaker` prints each prompt and reads the
answer from a stream (a terminal, or a file of answers: one line per prompt, ``y``/``n``
for questions, anything for "press Enter"); :class:`SimMaker` performs every action on the
simulated firmware itself (``--port sim``), which is how the tests run the whole procedure.

Checks, in order: the firmware's version and protocol hash (PING); the EEPROM
configuration; the e-stop circuit and the motor-power contactor (pressed: circuit open,
power off; released: closed, on); each limit switch (asserted while pressed, released
after); the hold and resume buttons (their events); the spoon's load cell (tared empty, scaled with
a known mass: :mod:`robobk.hardware.doctor_load`); steps per radian (each joint moved by
``jog_deg`` of the arm file's steps, confirmed by the maker); and ``home_steps``, measured
by a guided homing: with the arm in its home pose the firmware declares the home pose's
motor steps there, then homes the switch joints, and its HOMED event reports where each
switch opened in those coordinates.  The result is a hardware file for
``robobk run --hardware FILE`` (and the same ``HOME_POSITION`` stored in the firmware's
EEPROM).

Examples
--------
>>> r = DoctorReport()
>>> r.check("firmware", True, "version 2.0")
>>> r.ok, r.to_dict()["checks"][0]["name"]
(True, 'firmware')
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .errors import CommandRejected, LinkError
from .frames import enum_name
from .link import Link
from .protocol_gen import (FIRMWARE_VERSION, PROTOCOL_HASH, PROTOCOL_VERSION, Alarm, Command,
                           Config, ConfigState, Event, Flag, State)

__all__ = ["DoctorReport", "TerminalMaker", "SimMaker", "run_doctor"]

#: how long the maker has for each action (seconds)
ACTION_TIMEOUT_S = 60.0
LIMIT_FLAGS = (Flag.LIMIT_X, Flag.LIMIT_Y, Flag.LIMIT_Z)


@dataclass
class DoctorReport:
    """The checks made, each ``{name, ok, detail}``, and what was measured."""

    checks: list = field(default_factory=list)
    measured: dict = field(default_factory=dict)

    def check(self, name: str, ok: bool, detail: str) -> None:
        self.checks.append({"name": name, "ok": bool(ok), "detail": detail})

    @property
    def ok(self) -> bool:
        return all(c["ok"] for c in self.checks)

    def to_dict(self) -> dict:
        return {"ok": self.ok, "checks": self.checks, "measured": self.measured}


class TerminalMaker:
    """A person at the bench: prompts on ``out``, answers from ``inp`` (a terminal or a
    file of answers)."""

    def __init__(self, inp, out):
        self.inp, self.out = inp, out

    def _line(self) -> str:
        line = self.inp.readline()
        if not line:
            raise EOFError("no answer (end of input)")
        return line.strip().lower()

    def act(self, action: str, text: str) -> None:
        self.out.write(f"doctor: {text}, then press Enter: ")
        self.out.flush()
        self._line()

    def confirm(self, question: str, **_) -> bool:
        self.out.write(f"doctor: {question} [y/n] ")
        self.out.flush()
        return self._line().startswith("y")


class SimMaker:
    """The maker's hands on the simulated firmware: each prompt is done through the
    harness, each question answered from the simulated arm's own step counters."""

    def __init__(self, sim, arm, cell_offset: int = 0, cell_scale: float = 213850.0):
        self.sim, self.arm = sim, arm
        self.cell_offset, self.cell_scale = cell_offset, cell_scale   # counts, counts per N
        self._pos0 = None

    def act(self, action: str, text: str) -> None:
        kind, _, arg = action.partition(":")
        if kind == "estop":
            self.sim.press_abort(arg == "press")
        elif kind == "limit":
            axis, state = arg.split(",")
            self.sim.force_limit(int(axis), True if state == "press" else None)
        elif kind == "button":
            name, state = arg.split(",")
            self.sim.press_button(name, state == "press")
        elif kind == "mark":            # remember the physical position (before a jog)
            self._pos0 = self.sim.status().pos
        elif kind == "load":            # the emulated bridge: its own offset and sensitivity
            grams = float(arg.split(":")[1]) if arg.startswith("mass:") else 0.0
            counts = self.cell_offset + grams / 1000 * 9.80665 * self.cell_scale
            self.sim.ctl(f"hx711 {int(round(counts))}")
        # "home_pose": the simulated arm powers up in its home pose

    def confirm(self, question: str, joint=None, expected_deg=None, **_) -> bool:
        if joint is None:
            return True
        moved = self.sim.status().pos[joint] - self._pos0[joint]
        deg = np.degrees(moved * 2 * np.pi / self.arm.steps_per_rev[joint])
        return abs(deg - expected_deg) <= 0.5


def _wait(link, pred, timeout=ACTION_TIMEOUT_S, period=0.02):
    """Poll STATUS until ``pred(status)``; the last status and whether it held.  On the
    simulated firmware in lockstep, each poll lets ``period`` of its time pass."""
    deadline = time.monotonic() + timeout
    while True:
        st = link.command(Command.STATUS)
        if pred(st):
            return st, True
        if time.monotonic() > deadline:
            return st, False
        if link.sim_clock is not None:
            link.sim_clock.grant(period)
        time.sleep(period)


def _wait_event(link, kind, timeout=ACTION_TIMEOUT_S, period=0.02):
    """The next ``kind`` event (LinkError if none within ``timeout``), letting the
    simulated firmware's time pass meanwhile, and STATUS polls feed its watchdog."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            return link.wait_event(kind, timeout=period)
        except LinkError:
            if time.monotonic() > deadline:
                raise
        link.command(Command.STATUS)
        if link.sim_clock is not None:
            link.sim_clock.grant(period)


def _at_rest(st) -> bool:
    return st["state"] in (State.IDLE, State.ALARM, State.DISABLED) and st["queue"] == 0


def run_doctor(link: Link, maker, arm, home_q, options, jog_deg: float = 10.0,
               timeout: float = ACTION_TIMEOUT_S, load_mass_g: float = 100.0) -> DoctorReport:
    """Run every check (see the module notes); returns the report, with the measured
    ``home_steps`` and the hardware file's content in ``report.measured``.  ``timeout``:
    seconds the maker has for each action; ``load_mass_g``: the load cell's calibration
    mass (below the contact limit's weight, 408 g at 4 N)."""
    from .doctor_load import calibrate_load_cell

    from ..motion import angles_to_steps

    r = DoctorReport()
    info = link.command(Command.PING)
    r.check("firmware", info["firmware"] == FIRMWARE_VERSION and info["protocol"] == PROTOCOL_VERSION,
            f"firmware {info['firmware'] >> 8}.{info['firmware'] & 0xFF} (expected "
            f"{FIRMWARE_VERSION >> 8}.{FIRMWARE_VERSION & 0xFF}), protocol {info['protocol']} "
            f"(expected {PROTOCOL_VERSION})")
    r.check("protocol hash", info["protocol_hash"] == PROTOCOL_HASH,
            f"{info['protocol_hash']:#010x} (this host: {PROTOCOL_HASH:#010x}"
            + ("" if info["protocol_hash"] == PROTOCOL_HASH else "; reflash the firmware") + ")")
    st = link.command(Command.STATUS)
    cfg_alarm = st["alarm"] == Alarm.CONFIG
    # a refused image is what the doctor repairs: reported, and replaced at the end
    r.check("EEPROM configuration", True,
            "refused (corrupt or foreign): replaced by a valid one at the end" if cfg_alarm
            else "accepted or erased")
    if st["alarm"] not in (Alarm.NONE, Alarm.CONFIG):
        link.command(Command.RESET_ALARM, check=False)

    # e-stop circuit and contactor
    maker.act("estop:press", "press the e-stop")
    st, held = _wait(link, lambda s: s["flags"] & Flag.ESTOP_PIN and not s["flags"] & Flag.POWER, timeout)
    r.check("e-stop pressed", held, "circuit open and motor power off" if held else
            f"expected the circuit open and the contactor released, found flags {st['flags']:#04x}")
    maker.act("estop:release", "release the e-stop")
    st, held = _wait(link, lambda s: not s["flags"] & Flag.ESTOP_PIN and s["flags"] & Flag.POWER, timeout)
    r.check("e-stop released", held, "circuit closed and motor power on" if held else
            f"expected the circuit closed and the contactor energised, found flags {st['flags']:#04x}")
    _wait(link, lambda s: link.command(Command.RESET_ALARM, check=False) == {}
          or s["alarm"] in (Alarm.NONE, Alarm.CONFIG), timeout=5.0)

    # limit switches, with the drives off (nothing is homed, so no switch latches an alarm)
    for i, flag in enumerate(LIMIT_FLAGS):
        maker.act(f"limit:{i},press", f"press and hold the J{i + 1} limit switch")
        st, held = _wait(link, lambda s, f=flag: s["flags"] & f, timeout)
        maker.act(f"limit:{i},release", f"release the J{i + 1} limit switch")
        st2, released = _wait(link, lambda s, f=flag: not s["flags"] & f, timeout)
        r.check(f"J{i + 1} limit switch", held and released,
                "asserted when pressed, released after" if held and released else
                f"expected asserted then released, found {'asserted' if held else 'never asserted'}"
                f" / {'released' if released else 'never released'}")

    # hold and resume buttons
    link.drain_events()
    for name, kind in (("hold", Event.HOLD), ("resume", Event.RESUME)):
        maker.act(f"button:{name},press", f"press the {name} button")
        try:
            _wait_event(link, kind, timeout)
            seen = True
        except LinkError:
            seen = False
        maker.act(f"button:{name},release", f"release the {name} button")
        r.check(f"{name} button", seen, f"{kind.name} event" if seen else f"no {kind.name} event")

    # the spoon's load cell (drives off); a latched CONTACT/LOADCELL is cleared once it reads
    calibrate_load_cell(link, maker, r, load_mass_g, timeout)
    link.command(Command.RESET_ALARM, check=False)

    if not r.ok:
        r.check("motion", False, "not tried: the inputs above must work before the arm moves")
        return r
    try:
        _motion_checks(link, maker, arm, home_q, options, jog_deg, timeout, r, cfg_alarm)
    except CommandRejected as exc:
        st = link.command(Command.STATUS)
        r.check("motion", False, f"{exc} (alarm {enum_name(Alarm, st['alarm'])}, flags "
                f"{st['flags']:#04x})")
        link.command(Command.DISABLE, check=False)
    return r


def _motion_checks(link, maker, arm, home_q, options, jog_deg, timeout, r, cfg_alarm):
    """Steps per radian and the guided homing (see the module notes)."""
    from ..motion import angles_to_steps

    # guided homing: the home pose's motor steps declared there, then the switches found
    home_m = [int(x) for x in angles_to_steps(home_q, arm)]
    maker.act("home_pose", "with the drives off, put the arm in its home pose "
              f"({', '.join(f'{np.degrees(x):.0f}' for x in home_q)} deg)")
    for ax in range(4):
        link.command(Command.SET_CONFIG, Config.HOMING_DIR, ax, 0)
        link.command(Command.SET_CONFIG, Config.HOME_POSITION, ax, home_m[ax])
    link.command(Command.ENABLE)
    link.command(Command.HOME, 0x0F)
    _wait(link, lambda s: s["homed"] == 0x0F and _at_rest(s), timeout)

    # steps per radian: jog each joint by jog_deg of the arm file's steps
    for i in range(4):
        st = link.command(Command.STATUS)
        pos = [st[f"pos{k}"] for k in range(4)]
        n = int(round(np.radians(jog_deg) * arm.steps_per_rev[i] / (2 * np.pi)))
        maker.act("mark", f"watch joint J{i + 1}")
        goal = list(pos)
        goal[i] = pos[i] + n
        link.command(Command.MOVE, *goal, 0)
        _wait(link, _at_rest, timeout)
        ok = maker.confirm(f"did J{i + 1} turn by {jog_deg:g} deg?", joint=i, expected_deg=jog_deg)
        link.command(Command.MOVE, *pos, 0)
        _wait(link, _at_rest, timeout)
        r.check(f"J{i + 1} steps per radian", ok,
                f"{arm.steps_per_rev[i] / (2 * np.pi):.2f} steps/rad (arm file), "
                + ("confirmed" if ok else f"the joint did not turn by {jog_deg:g} deg"))

    for ax in range(3):
        link.command(Command.SET_CONFIG, Config.HOMING_DIR, ax, -1)
        link.command(Command.SET_CONFIG, Config.HOME_POSITION, ax, 0)
        link.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, int(options.homing_speed[ax]))
        link.command(Command.SET_CONFIG, Config.HOMING_PULLOFF, ax, int(options.homing_pulloff[ax]))
    link.drain_events()             # the declaring HOME's HOMED, the jogs' MOVE_DONEs
    link.command(Command.HOME, 0x07)
    try:
        ev = _wait_event(link, Event.HOMED, timeout)
        home_steps = [int(ev.fields[f"pos{i}"]) for i in range(3)] + [home_m[3]]
        r.check("homing", True, "home_steps " + ", ".join(map(str, home_steps))
                + " (where each switch opened, in the home pose's motor steps)")
    except LinkError:
        home_steps = None
        st = link.command(Command.STATUS)
        r.check("homing", False, f"no HOMED event (alarm {st['alarm']})")
    link.command(Command.DISABLE)

    if home_steps is not None:
        for ax in range(4):
            link.command(Command.SET_CONFIG, Config.HOME_POSITION, ax, home_steps[ax])
        link.command(Command.SET_CONFIG, Config.HOMING_DIR, 3, 0)
        link.command(Command.SAVE_CONFIG)
        saved = _wait_event(link, Event.CONFIG_SAVED, timeout).fields["ok"] == 1
        r.check("EEPROM saved", saved, "HOME_POSITION and the load cell's tare and scale stored "
                "in the firmware's EEPROM"
                if saved else "the EEPROM did not read back valid")
        if saved and cfg_alarm:
            link.command(Command.RESET_ALARM, check=False)
        r.measured["home_steps"] = home_steps
        r.measured["hardware_file"] = {
            "home_on_start": True,
            "home_steps": home_steps,
            "homing_speed": [int(x) for x in options.homing_speed],
            "homing_pulloff": [int(x) for x in options.homing_pulloff],
            "park_steps": home_m,
        }
    r.measured["config_state"] = ConfigState.VALID.name if r.ok else None


def check_stored_home(link: Link, home_steps, port) -> None:
    """Refuse (:class:`~robobk.errors.RobobkError`) unless the board holds ``home_steps``,
    the home positions of the hardware file, and its EEPROM image was accepted (a real arm's
    run: ``SerialPlant(require_stored_home=True)``).  Only STATUS and GET_CONFIG are sent:
    nothing moves."""
    from ..errors import RobobkError

    st = link.command(Command.STATUS)
    if st["alarm"] == Alarm.CONFIG:
        raise RobobkError(
            "the board's EEPROM configuration: expected the one robobk doctor stored, found it "
            f"refused (corrupt or another firmware's): run robobk doctor --port {port} to "
            "measure the home positions again and store them; nothing moved")
    held = [int(link.command(Command.GET_CONFIG, Config.HOME_POSITION, ax)["value"])
            for ax in range(4)]
    want = [int(x) for x in home_steps]
    if held != want:
        raise RobobkError(
            f"home_steps: expected the hardware file and the board to agree, found the file's "
            f"{want} and the board's {held} (its EEPROM: all zeros when erased, e.g. by "
            f"reflashing); run robobk doctor --port {port} again to measure them on this arm "
            "and store both, or pass the hardware file doctor wrote for this board; nothing moved")
