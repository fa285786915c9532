"""Faults of the firmware side, injected into the simulated firmware (``--plant sim``).

:class:`SimFaults` sits between the campaign's :class:`~robobk.campaign.inject.FaultyPlant`
and a :class:`~robobk.plants.serial.SerialPlant` on the firmware in simavr (with its Drake
twin).  It breaks what lies between the host and the controller:

``link_dropped``
    Every frame the host sends is lost for ``duration_s`` (the host retransmits, then
    reports the link lost; past 250 ms the firmware's watchdog stops the drives).
``link_delayed``
    Every frame the host sends leaves ``size`` ms of simulated time late.
``link_babbling``
    ``size`` garbage bytes go into the controller's UART every 10 ms (it must accept no
    frame from them and make no step).
``host_hang``
    The host says nothing for ``duration_s`` while the firmware's time runs on: its
    watchdog must stop the drives within ``WATCHDOG_MS``.
``mcu_reset``
    The controller resets (the reset line; BOOT, unhomed, drivers off).
``power_loss``
    The motor power drops out for ``duration_s`` with the e-stop circuit closed (the
    contactor's feedback says so; the firmware latches alarm CONTACTOR).
``load_cell_dead``
    The spoon's HX711 stops raising data-ready for ``duration_s`` (for good: ``None``), as an
    unplugged amplifier (the harness' ``hx711_mode dead``; the firmware latches LOADCELL).

It also measures, for every press of the e-stop button (the twin's person drives the
firmware's abort pin), the simulated time from the press to the last step pulse (every
press is checked against the bound; ``pulse_latencies`` keeps those made while the motors
were stepping, the campaign's figure), and
checks the watchdog: after a hang longer than the watchdog the drivers must be off and the
last step pulse no later than ``WATCHDOG_MS`` + ``PULSE_BOUND_S`` after the host fell
silent.  Its ``violations`` join the scenario's.
"""

from __future__ import annotations

import numpy as np

from ..hardware.protocol_gen import F_CPU, WATCHDOG_MS

__all__ = ["SimFaults", "SIM_FAULTS", "PULSE_BOUND_S"]

#: fault kinds this layer injects (the others go to FaultyPlant or the twin's person)
SIM_FAULTS = ("link_dropped", "link_delayed", "link_babbling", "host_hang", "mcu_reset",
              "power_loss", "load_cell_dead")
#: e-stop press (or watchdog expiry) to the last step pulse: the firmware's bound
PULSE_BOUND_S = 0.002
#: babbling: garbage is injected once per this much simulated time
BABBLE_EVERY_S = 0.01
#: a press counts as one during a move when a step pulse came this little before it: ten
#: times the widest gap between pulses (of all axes together) in a meal's slowest moves,
#: about 5 ms, so a press mid-move never falls between two pulses and out of the figure
MOVING_S = 0.05
#: a press is measured this long after it (the step ISR has long stopped by then)
MEASURE_AFTER_S = 0.02


class SimFaults:
    """See the module notes.  Attributes it does not define are the serial plant's."""

    def __init__(self, plant, faults, seed):
        from dataclasses import replace

        self.inner = plant
        self.sim = plant.sim
        #: the plant's time when the meal starts (its clock ran through homing): fault times
        #: count from here
        self.t0 = plant.now()
        self.faults = sorted((replace(f, at_s=f.at_s + self.t0) for f in faults
                              if f.kind in SIM_FAULTS), key=lambda f: f.at_s)
        self.rng = np.random.default_rng(seed)
        self.injected: list[dict] = []
        self.violations: list[dict] = []
        self.pulse_latencies: list[float] = []
        self._started: set[int] = set()
        self._ended: set[int] = set()
        self._active: dict[str, object] = {}
        self._presses: list[tuple[int, bool]] = []   # (press cycle, while stepping), unmeasured
        self._hang = None                      # (cycle the host fell silent, fault)
        self._next_babble = 0.0
        self.frames_dropped = 0
        self._send = plant.link.send_raw
        plant.link.send_raw = self._send_raw
        self._press = self.sim.press_abort
        self.sim.press_abort = self._press_abort
        # simulator position - firmware counter (steps), taken now: homed and parked, at rest
        fw = plant._poll()
        self._last_pos = np.array(self.sim.status().pos, dtype=float)
        self._offset = self._last_pos - np.array([fw[f"pos{i}"] for i in range(4)], dtype=float)
        plant._mirror = self._mirror           # the twin follows the simulator's truth

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def detach(self) -> None:
        """Undo the wrapping (before the serial plant is closed) and end what still lasts."""
        self.inner.link.send_raw = self._send
        self.sim.press_abort = self._press
        self.inner.__dict__.pop("_mirror", None)
        if "power_loss" in self._active:
            self.sim.contactor("auto")
        self._active.clear()

    # -- the plant protocol ------------------------------------------------------------------
    def now(self) -> float:
        return self.inner.now()

    def advance(self, dt: float) -> None:
        self._apply()
        if self._hang is not None:
            self.inner._pass(dt)           # the firmware's time runs, the host is silent
        else:
            if "link_babbling" in self._active:
                self._babble()
            self.inner.advance(dt)
        self._apply()
        self._measure()

    def observe_place(self, place: str) -> None:
        self._mirror()             # the monitor judges the new place from now on, not before
        self.inner.observe_place(place)

    def events(self):
        if self._hang is not None:
            return []                      # a hung host reads nothing; it all comes after
        self._mirror()                     # the twin is up to date before the host reacts
        return self.inner.events()

    def _mirror(self) -> None:
        """Bring the twin (whose safety monitor judges the scenario) to the simulator's true
        positions and drives: the serial plant knows them only from its last STATUS, which
        is stale while the link is down, and the arm may have moved meanwhile."""
        from ..hardware import State
        from ..motion import steps_to_angles

        serial = self.inner
        st = self.sim.status()
        pos = np.array(st.pos, dtype=float)
        fw = serial._status
        if (fw is not None and fw["state"] == State.IDLE and fw["homed"] == 0x0F
                and np.array_equal(pos, self._last_pos)):
            # homed and at rest: the firmware's counters and the simulator's positions differ
            # by the homing offset (it changes when the firmware homes again; a reset zeroes
            # the counters but leaves the arm, and the offset, where they were)
            self._offset = pos - np.array([fw[f"pos{i}"] for i in range(4)], dtype=float)
        self._last_pos = pos
        on = st.enabled and st.raw.get("power", "1") == "1"
        # every step of the gap (the link may have been down for seconds): the twin's monitor
        # sees the motion before the host reacts to what the gap hid
        serial.mirror_to(serial.now(), steps_to_angles(pos - self._offset, serial.arm), on,
                         max_steps=10**6)

    # -- the wrapped wire and button ---------------------------------------------------------
    def _send_raw(self, data: bytes):
        if self._hang is not None:
            return                         # a hung host sends nothing (whatever its actions do)
        if "link_dropped" in self._active:
            self.frames_dropped += 1
            return
        f = self._active.get("link_delayed")
        if f is not None:
            self.inner._pass(f.size / 1000.0)
        self._send(data)

    def _press_abort(self, pressed: bool = True) -> int:
        moving = False
        if pressed:
            st = self.sim.status()
            moving = st.last_step > 0 and st.cycle - st.last_step < MOVING_S * F_CPU
        cycle = self._press(pressed)
        if pressed:
            self._presses.append((cycle, moving))
        return cycle

    # -- scheduling -------------------------------------------------------------------------
    def _apply(self) -> None:
        t = self.inner.now()
        for i, f in enumerate(self.faults):
            if i not in self._started and t >= f.at_s:
                self._started.add(i)
                self.injected.append({"t": round(t, 4), "fault": f.kind, "what": "start"})
                self._start(f)
            elif (i in self._started and i not in self._ended and f.duration_s is not None
                  and t >= f.at_s + f.duration_s):
                self._ended.add(i)
                self.injected.append({"t": round(t, 4), "fault": f.kind, "what": "end"})
                self._end(f)

    def _start(self, f) -> None:
        if f.kind == "mcu_reset":
            self.sim.reset()
            return
        if f.kind == "power_loss":
            self.sim.contactor("drop")
        if f.kind == "load_cell_dead":
            self.sim.ctl("hx711_mode dead")
        if f.kind == "host_hang":
            self._hang = (self.sim.clock.cycle, f)
        self._active[f.kind] = f

    def _end(self, f) -> None:
        self._active.pop(f.kind, None)
        if f.kind == "power_loss":
            self.sim.contactor("auto")
        elif f.kind == "load_cell_dead":
            self.sim.ctl("hx711_mode ok")
        elif f.kind == "host_hang":
            self._check_watchdog()
            self._hang = None

    def _babble(self) -> None:
        t = self.inner.now()
        if t < self._next_babble:
            return
        self._next_babble = t + BABBLE_EVERY_S
        n = max(1, int(self._active["link_babbling"].size))
        self.sim.inject(self.rng.integers(0, 256, n, dtype=np.uint8).tobytes())

    # -- measurements and checks ------------------------------------------------------------
    def _measure(self) -> None:
        if not self._presses:
            return
        now = self.sim.clock.cycle
        due = [p for p in self._presses if now - p[0] >= MEASURE_AFTER_S * F_CPU]
        if not due:
            return
        last = self.sim.status().last_step
        for p in due:
            self._presses.remove(p)
            c, moving = p
            lat = max(0, last - c) / F_CPU
            if moving:                     # the figure: presses while the motors stepped
                self.pulse_latencies.append(lat)
            if lat > PULSE_BOUND_S:
                self._add("estop_pulse", f"a step pulse {lat * 1000:.3f} ms after the e-stop "
                          f"was pressed (bound {PULSE_BOUND_S * 1000:.0f} ms)")

    def _check_watchdog(self) -> None:
        silent, f = self._hang
        st = self.sim.status()
        hung_s = (st.cycle - silent) / F_CPU
        if hung_s < WATCHDOG_MS / 1000.0 + MEASURE_AFTER_S:
            return                         # too short for the watchdog to have to act
        bound = silent + (WATCHDOG_MS / 1000.0 + PULSE_BOUND_S) * F_CPU
        if st.enabled:
            self._add("watchdog", f"the drivers are still enabled after the host was silent "
                      f"{hung_s:.3f} s (watchdog {WATCHDOG_MS} ms)")
        if st.last_step > bound:
            self._add("watchdog", f"a step pulse {(st.last_step - silent) / F_CPU:.4f} s after "
                      f"the host fell silent (watchdog {WATCHDOG_MS} ms + "
                      f"{PULSE_BOUND_S * 1000:.0f} ms)")

    def _add(self, check, message) -> None:
        self.violations.append({"check": check, "t": round(self.inner.now(), 4),
                                "message": message})

    @property
    def done(self) -> bool:
        return all(i in self._started and (f.duration_s is None or i in self._ended)
                   for i, f in enumerate(self.faults))
