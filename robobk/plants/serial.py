"""``SerialPlant``: the :class:`~robobk.plants.Plant` protocol over the RoboBK firmware.

The same class drives the real arm (``SerialPlant("/dev/ttyACM0")``) and the firmware in
the loop (``SerialPlant("sim")`` starts :class:`~robobk.hardware.sim.SimFirmware`, the
real ELF in simavr behind a pseudo-terminal).

Mapping
    Joint angles ↔ motor steps through :func:`robobk.motion.angles_to_steps` and
    :func:`~robobk.motion.steps_to_angles` (the J2→J3 belt coupling included).  The
    firmware counts absolute motor steps from its homing switches; ``home_steps`` is the
    motor position at the switches (``HOME_POSITION``).
Moves
    A synchronised trapezoid (at any speed scale) is one firmware MOVE whose cruise is the
    trajectory's.  Any other trajectory becomes at most ``max_segments`` MOVEs (absolute
    targets at evenly spaced knots), each capped at the slowest speed of the motors and of
    the spoon inside its segment (``serial_moves``): the firmware's look-ahead joins them
    at junction speeds into one profile, so a governed approach never runs faster than the
    trajectory between two knots, and never stops at a knot.  The firmware never exceeds its speed and acceleration limits.
Clock
    On the arm, :meth:`now` is the host's monotonic clock.  On the simulated firmware it is
    the simulated time (the AVR's cycle count): the simulator runs in lockstep with this
    plant, as far as :meth:`advance` lets time pass, so a loaded host slows the whole meal
    down instead of letting the arm's time run away from the supervisor.  Homing and
    parking limits are measured on the same clock.
Events
    Firmware events become plant events: MOVE_DONE of the last MOVE → ``move_done``;
    ESTOP from the pin, or the e-stop flag first seen in a STATUS (the event may be lost
    with a corrupted frame) → ``estop_pressed`` once (and the release → ``estop_released``);
    WATCHDOG → ``link_lost``; LIMIT_HIT → ``limit``; FAULT → ``fault`` (a code this host
    does not know is a fault named ``UNKNOWN_<code>``); HOLD / RESUME (the shield's A1 and
    A2 buttons) → ``hold_pressed`` / ``resume_pressed``; an unexpected BOOT →
    ``controller_reset``.  A failing link → ``link_lost``.  Each fault ends a move in
    progress with ``move_stopped``.
Digital twin
    With ``twin`` (a :class:`~robobk.plants.drake.DrakePlant`), the Drake scene follows
    the firmware's reported joint positions: the twin's camera frame is this plant's
    camera frame, its collision and safety checks and its scripted person keep working,
    and their events are forwarded.  With the simulated firmware the twin person's
    e-stop button drives the firmware's abort pin (A0), so the firmware halts itself and
    its ESTOP event is what the supervisor sees.  Attributes the protocol does not define
    (``person``, ``monitor``, ``observe_place``...) are the twin's.
Watchdog
    :meth:`bind_watchdog` (called by :func:`robobk.meal.assemble`) ties the link's heartbeat
    to the supervisor loop: it beats (on the plant's clock) only while the loop's watchdog
    holds it alive, so a hung loop lets the firmware's watchdog disable the drives.  Homing,
    parking and waiting for a stop — bounded waits in the loop's own thread — kick it.
The spoon's load cell
    :meth:`load_reading` is the firmware's: the force and sample counter of the last STATUS
    (``load_mn``, ``load_seq``), unhealthy once the firmware reported LOADCELL.  The
    firmware's own contact limit (``CONTACT_LIMIT``) is set from ``safety.contact_limit_n``;
    its CONTACT alarm arrives as ``fault`` (code ``CONTACT``).  On the simulated firmware the
    twin's cell (the food on its spoon, its contact force) drives the emulated HX711's
    reading, so the firmware — not the twin — halts on a contact.
Recovery
    After an alarm the firmware refuses to move until RESET_ALARM and HOME:
    :meth:`enable_drives` does both (the arm drives to its switches and back off).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np

from ..errors import PlantFault, RobobkError
from ..hardware import (Alarm, Command, CommandRejected, Config, Event, Flag, Link, LinkError,
                        State)
from ..hardware.frames import enum_name
from ..hardware.protocol_gen import CONFIG_RANGE, F_CPU, MOVE_QUEUE, MOVE_TARGET_MAX
from ..kinematics import default_arm
from ..motion import angles_to_steps, steps_to_angles
from .base import JointState, PlantEvent
from .loadcell import LoadReading
from .serial_moves import plain_trapezoid_cruise, segment_caps

__all__ = ["SerialPlant", "SerialPlantOptions", "MOVE_TARGET_MAX"]

#: simulated firmware: the longest stretch of plant time between two STATUS polls (the
#: firmware's watchdog is 250 ms)
_SIM_POLL_S = 0.05
#: simulated firmware: a STATUS request's 7 bytes on the line, after which the firmware
#: reads its counters
_STATUS_LATENCY_S = 7 * 10 / 115200
#: the twin follows the measured positions in steps of at least this much plant time: a
#: speed measured over a shorter interval would be mostly the one-step quantisation of the
#: counters (a J1 step moves the spoon about 0.4 mm), a longer one would let the twin lag
#: (the emergency-stop check P10 allows 50 ms)
_MIRROR_MIN_S = 0.04


@dataclass(frozen=True)
class SerialPlantOptions:
    """Host-side settings of the hardware plant (the firmware's config is sent from here)."""

    home_on_start: bool = True
    home_timeout_s: float = 30.0
    #: motor steps where each switch opens (the firmware's HOME_POSITION)
    home_steps: tuple[int, int, int, int] = (0, 0, 0, 0)
    homing_speed: tuple[int, int, int, int] = (400, 400, 400, 0)
    homing_pulloff: tuple[int, int, int, int] = (40, 40, 40, 0)
    #: motor steps to move to after homing (the switches lie beyond the joint limits)
    park_steps: tuple[int, int, int, int] | None = None
    max_segments: int = MOVE_QUEUE          # firmware MOVEs per trajectory (<= MOVE_QUEUE)
    #: steps/s an axis' speed may jump where two MOVEs meet (the firmware's JUNCTION_DV)
    junction_dv: tuple[int, int, int, int] = (40, 40, 40, 20)
    #: switch positions of the simulated arm, in steps from where it powers up
    sim_limit_at: tuple[int, int, int] = (-200, -200, -200)

    def problem(self):
        """The first value the firmware or the plant cannot use, as ``(key path, expected,
        found)``, or ``None``.  (Types are checked by the loader; this checks ranges, so a
        bad file fails before the port is opened, not with a NAK or a traceback mid-run.)"""
        import math

        t = self.home_timeout_s
        if not (isinstance(t, (int, float)) and math.isfinite(t) and t > 0):
            return ("home_timeout_s",), "a positive number of seconds", repr(t)
        if not 1 <= self.max_segments <= MOVE_QUEUE:
            return ("max_segments",), f"an integer in 1..{MOVE_QUEUE}", repr(self.max_segments)
        hp_lo, hp_hi = CONFIG_RANGE[Config.HOME_POSITION]
        hs_lo, hs_hi = CONFIG_RANGE[Config.HOMING_SPEED]
        po_lo, po_hi = CONFIG_RANGE[Config.HOMING_PULLOFF]
        jd_lo, jd_hi = CONFIG_RANGE[Config.JUNCTION_DV]
        checks = [("home_steps", self.home_steps, range(4), hp_lo, hp_hi, False),
                  ("junction_dv", self.junction_dv, range(4), jd_lo, jd_hi, False),
                  ("homing_speed", self.homing_speed, range(3), hs_lo, hs_hi, True),
                  ("homing_pulloff", self.homing_pulloff, range(3), po_lo, po_hi, False)]
        if self.park_steps is not None:
            checks.append(("park_steps", self.park_steps, range(4), -MOVE_TARGET_MAX,
                           MOVE_TARGET_MAX, False))
        for key, vals, axes, lo, hi, zero_ok in checks:
            for i in axes:
                v = vals[i]
                if not (lo <= v <= hi or (zero_ok and v == 0)):
                    zero = "0 (no switch) or " if zero_ok else ""
                    return (key, i), f"{zero}an integer in {lo}..{hi} (the firmware's range)", repr(v)
        return None


class SerialPlant:
    """A :class:`~robobk.plants.Plant` on the firmware; see the module notes.

    Parameters
    ----------
    port : str
        A pyserial URL, or ``"sim"`` for the firmware in simavr.
    arm : robobk.kinematics.Arm, optional
    options : SerialPlantOptions, optional
    twin : DrakePlant, optional
        Digital twin that mirrors the reported positions (camera, collisions, person).
    require_stored_home : bool
        The real arm (``robobk run --port P``): before anything is sent that changes the
        board's state, read the home positions it holds (loaded from its EEPROM at boot,
        where ``robobk doctor`` stored them) and refuse (:class:`RobobkError`, nothing
        moved) unless they are ``options.home_steps`` and the EEPROM image was accepted
        (:func:`robobk.hardware.doctor.check_stored_home`).
    limits : robobk.safety.SafetyLimits, optional
        The safety thresholds (``contact_limit_n`` goes to the firmware); default the twin's,
        else ``models/supervisor.yaml``'s.
    """

    n_joints = 4

    def __init__(self, port: str, arm=None, options: SerialPlantOptions | None = None,
                 twin=None, require_stored_home: bool = False, limits=None):
        self.arm = arm or default_arm()
        self.options = options or SerialPlantOptions()
        bad = self.options.problem()
        if bad is not None:
            key = ".".join(str(k) for k in bad[0])
            raise RobobkError(f"SerialPlantOptions {key}: expected {bad[1]}, found {bad[2]}")
        from ..config.options import park_problem

        bad = park_problem(self.options.park_steps, self.arm)   # before the port is opened
        if bad is not None:
            raise RobobkError(f"SerialPlantOptions park_steps.{bad[0]}: expected {bad[1]}, "
                              f"found {bad[2]}")
        self.twin = twin
        if limits is None:
            from ..safety import load_safety_limits
            limits = getattr(twin, "_limits", None) or load_safety_limits()
        self._contact_limit_mn = int(round(limits.contact_limit_n * 1000))
        if twin is not None:
            twin.cell_halts = False       # the firmware halts on a contact, not its twin
        self._cell_dead = False
        self._hx_counts = None
        self.sim = None
        if port == "sim":
            from ..hardware.sim import SimFirmware

            # in lockstep with this plant (see the module notes); at normal priority, as its
            # time no longer runs away from a starved host
            self.sim = SimFirmware(clock="lockstep",
                                   limit_at=dict(enumerate(self.options.sim_limit_at)))
            port = self.sim.port
        self.port = port
        self._t0 = 0.0
        self._t0 = self.now()
        self._estop_seen = False
        self._events: list[PlantEvent] = []
        self._fw_events: list = []
        self._ev_lock = threading.Lock()
        self._move = None            # dict(id, tag, fw_id, stopping)
        self._move_seq = 0
        self._status = None
        self._link_ok = True
        self._watchdog = None
        self._q_prev = None
        self._qd = np.zeros(4)
        try:
            if self.sim is not None:
                # the firmware's time passes only when this plant lets it, and every
                # advance() polls STATUS at least every _SIM_POLL_S of that time; the
                # heartbeat, as on the arm, PINGs after 100 ms of simulated time without one
                # (when something else lets that time pass: a hung loop).  An attempt is
                # retransmitted after 40 ms of *simulated* time; the wall-clock bound only
                # catches a dead simulator, so it is long (a loaded host may not schedule
                # the simulator for a second)
                self.link = Link(port, timeout=2.0, sim_clock=self.sim.clock)
            else:
                self.link = Link(port, timeout=0.1)
        except Exception:
            if self.sim is not None:
                self.sim.close()
            raise
        self.link.add_listener(self._on_fw_event)
        try:
            if require_stored_home:
                from ..hardware.doctor import check_stored_home
                check_stored_home(self.link, self.options.home_steps, self.port)
            self._configure()
            self._poll()
            if self.options.home_on_start:
                self.home()
        except BaseException:
            # a failed start (homing fault, NAK, Ctrl-C) leaves no drivers on, no simulator
            # and no heartbeat thread behind: nobody else holds this object to close it
            self.close()
            raise

    # ------------------------------------------------------------------ setup
    def _configure(self):
        o, arm = self.options, self.arm
        self.link.command(Command.SET_CONFIG, Config.CONTACT_LIMIT, 0, self._contact_limit_mn)
        spr = np.asarray(arm.steps_per_rev, dtype=float)
        vmax = np.rint(np.asarray(arm.v_max) * spr / (2 * np.pi)).astype(int)
        amax = np.rint(np.asarray(arm.a_max) * spr / (2 * np.pi)).astype(int)
        self._accel_steps = np.maximum(1, amax).astype(float)
        for ax in range(4):
            self.link.command(Command.SET_CONFIG, Config.MAX_SPEED, ax, max(1, int(vmax[ax])))
            self.link.command(Command.SET_CONFIG, Config.ACCEL, ax, max(1, int(amax[ax])))
            self.link.command(Command.SET_CONFIG, Config.HOME_POSITION, ax, int(o.home_steps[ax]))
            self.link.command(Command.SET_CONFIG, Config.JUNCTION_DV, ax, int(o.junction_dv[ax]))
            if ax < 3:
                self.link.command(Command.SET_CONFIG, Config.HOMING_SPEED, ax, int(o.homing_speed[ax]))
                self.link.command(Command.SET_CONFIG, Config.HOMING_PULLOFF, ax,
                                  int(o.homing_pulloff[ax]))

    def bind_watchdog(self, watchdog) -> None:
        """Gate the link's heartbeat on the supervisor loop's ``watchdog`` (see the module
        notes)."""
        self._watchdog = watchdog
        self.link.gate_heartbeat(watchdog.alive)

    def _kick(self) -> None:
        if self._watchdog is not None:
            self._watchdog.kick()

    def home(self):
        """Enable the drives and home every joint (blocking); PlantFault on failure."""
        st = self._poll()
        if st["alarm"] != Alarm.NONE:
            self.link.command(Command.RESET_ALARM)
        self.link.command(Command.ENABLE)
        with self._ev_lock:
            self._fw_events = [e for e in self._fw_events if e.kind != Event.HOMED]
        self.link.command(Command.HOME, 0x0F)
        deadline = self.now() + self.options.home_timeout_s
        while self.now() < deadline:
            st = self._poll()
            if st["alarm"] != Alarm.NONE:
                raise PlantFault(f"homing failed: alarm {enum_name(Alarm, st['alarm'])}")
            if st["homed"] == 0x0F and st["state"] == State.IDLE:
                self._drop_fw_events(Event.HOMED)
                if self.options.park_steps is not None:
                    self._park(deadline)
                return
            self._kick()
            self._pass(0.02)
        raise PlantFault(f"homing did not finish within {self.options.home_timeout_s} s "
                         "of plant time")

    def _park(self, deadline):
        self.link.command(Command.MOVE, *(int(s) for s in self.options.park_steps), 0)
        while self.now() < deadline:
            st = self._poll()
            if st["alarm"] != Alarm.NONE:
                raise PlantFault(f"parking after homing failed: alarm {enum_name(Alarm, st['alarm'])}")
            if st["state"] == State.IDLE and st["queue"] == 0:
                self._drop_fw_events(Event.MOVE_DONE)
                return
            self._kick()
            self._pass(0.02)
        raise PlantFault(f"parking after homing did not finish within home_timeout_s "
                         f"({self.options.home_timeout_s} s of plant time)")

    def _pass(self, dt: float) -> None:
        """Let ``dt`` of plant time pass without polling: sleep on the arm; on the simulated
        firmware, grant it ``dt`` and wait until it has run that far."""
        if self.sim is None:
            time.sleep(dt)
            return
        clk = self.sim.clock
        end = clk.cycle + int(dt * F_CPU)
        clk.grant_until(end)
        while clk.cycle < end:
            if self.sim._proc.poll() is not None:
                raise LinkError(f"the simulated firmware exited ({self.sim._proc.returncode})")
            time.sleep(0.0003)

    # ------------------------------------------------------------------ protocol
    def now(self) -> float:
        if self.sim is not None:
            return self.sim.clock.seconds - self._t0
        return time.monotonic() - self._t0

    def advance(self, dt: float) -> None:
        if self.sim is None:
            end = time.monotonic() + dt
            self._poll()
            self._pump()
            if self.twin is not None:
                self._mirror()
            left = end - time.monotonic()
            if left > 0:
                time.sleep(left)
            return
        end = self.now() + dt
        while True:
            self._poll()
            self._pump()
            left = end - self.now()
            if left <= 0:
                break
            self._pass(min(left, _SIM_POLL_S))
        if self.twin is not None:
            self._mirror()

    def move(self, trajectory, *, tag=None) -> int:
        self._move_seq += 1
        mid = self._move_seq
        if not self.drives_enabled:
            self._emit("move_rejected", move_id=mid, tag=tag, reason="drives disabled")
            return mid
        if self._move is not None:
            self._cancel_current()
            if not self._link_ok:          # the STOP found the link down: nothing is sent
                self._emit("move_rejected", move_id=mid, tag=tag, reason="link")
                return mid
        q = np.asarray(trajectory.q, dtype=float)
        if not np.all(self.arm.within_limits(q)):
            self._emit("move_rejected", move_id=mid, tag=tag, reason="joint limit")
            return mid
        t = np.asarray(trajectory.times, dtype=float) - float(trajectory.times[0])
        n = len(t) - 1
        k = max(1, min(self.options.max_segments, MOVE_QUEUE, n))
        cruise = plain_trapezoid_cruise(q, t, self.arm) if n else None
        if cruise is not None:
            k = 1   # the firmware's own synchronised trapezoid is this trajectory
        idx = sorted({int(round(i * n / k)) for i in range(1, k + 1)}) if n else [0]
        steps = angles_to_steps(q[idx], self.arm)
        caps = segment_caps(q, t, [0] + idx, self.arm) if cruise is None else None
        prev = angles_to_steps(q[0], self.arm)
        fw_id = None
        for j, i in enumerate(idx):
            # the firmware cruises a MOVE at L / duration at most: for a trapezoid its
            # cruise time; for a knot-to-knot segment, the time at segment_caps' cap (a
            # segment crossing into the governed zone runs at the governed speed throughout,
            # motors and spoon); whole milliseconds rounded up, never a faster cruise
            if cruise is not None:
                seg_t = cruise
            else:
                L = float(np.linalg.norm(steps[j] - prev))
                seg_t = L / caps[j] if caps[j] > 0 else 0.0
            prev = steps[j]
            ms = min(65535, int(np.ceil(seg_t * 1000 - 1e-9)))
            try:
                r = self.link.command(Command.MOVE, *(int(s) for s in steps[j]), ms)
            except CommandRejected as exc:
                if fw_id is not None:
                    self.link.command(Command.STOP)
                self._emit("move_rejected", move_id=mid, tag=tag,
                           reason=getattr(exc.error, "name", f"unknown_{exc.error}").lower())
                return mid
            except LinkError as exc:
                self._emit("link_lost", error=str(exc))
                self._emit("move_rejected", move_id=mid, tag=tag, reason="link")
                return mid
            fw_id = r["id"]
        self._move = {"id": mid, "tag": tag, "fw_id": fw_id, "stopping": False}
        return mid

    def stop(self) -> None:
        if self._move is not None:
            self._move["stopping"] = True
        if self._safe(Command.STOP) and self._move is not None:
            self._poll()      # a STATUS taken after the STOP: see _pump

    def estop(self) -> None:
        # on a dead link each command waits out its retries: no STATUS after a failed one
        ok = self._safe(Command.ESTOP)
        self._end_move("move_stopped", reason="estop")
        if ok:
            self._poll()

    def enable_drives(self) -> None:
        st = self._poll()
        if st["alarm"] != Alarm.NONE or st["homed"] != 0x0F:
            self.home()
        else:
            self.link.command(Command.ENABLE)
        self._poll()

    def disable_drives(self) -> None:
        ok = self._safe(Command.DISABLE)
        self._end_move("move_stopped", reason="drives disabled")
        if ok:
            self._poll()

    @property
    def drives_enabled(self) -> bool:
        st = self._status
        return bool(st and st["flags"] & 1 and st["alarm"] == Alarm.NONE)

    def joint_state(self) -> JointState:
        st = self._status or self._poll()
        moving = self._move is not None or st["state"] == State.MOVING
        return JointState(self.now(), tuple(self._q()), tuple(self._qd), moving,
                          self.drives_enabled)

    def camera_frame(self):
        return self.twin.camera_frame() if self.twin is not None else None

    def load_reading(self) -> LoadReading:
        """The spoon's load cell as the last STATUS reported it (see the module notes)."""
        st = self._status or self._poll()
        t = getattr(self, "_sample", (self.now(),))[0]
        healthy = not self._cell_dead and st["alarm"] != Alarm.LOADCELL
        return LoadReading(t, st["load_mn"] / 1000.0, st["load_seq"], healthy)

    def events(self) -> list[PlantEvent]:
        self._pump()
        out, self._events = self._events, []
        return out

    def snapshot(self) -> dict:
        st = self._status or {}
        return {"t": round(self.now(), 4), "q": [round(float(x), 6) for x in self._q()],
                "steps": [st.get(f"pos{i}") for i in range(4)],
                "state": State(st["state"]).name if st else None,
                "alarm": enum_name(Alarm, st["alarm"]) if st else None,
                "homed": st.get("homed"), "drives": self.drives_enabled,
                "moving": self._move is not None, "port": self.port}

    def close(self) -> None:
        try:
            self._safe(Command.DISABLE)
        finally:
            self.link.close()
            if self.sim is not None:
                self.sim.close()
            if self.twin is not None:
                self.twin.close()

    def __getattr__(self, name):
        # only reached for attributes this class lacks: person, monitor, observe_place...
        twin = self.__dict__.get("twin")
        if twin is not None:
            return getattr(twin, name)
        raise AttributeError(name)

    # ------------------------------------------------------------------ internals
    def _mirror(self):
        """Bring the twin to this plant's time, interpolating the measured positions.

        The twin steps in its own ``step_s``; the poll interval is uneven, so the motion
        between two samples at least ``_MIRROR_MIN_S`` apart (each stamped with the time the
        firmware read its counters) is spread over the twin steps that cover it: the twin's
        spoon speed, and its safety checks, see the real average speed over that interval.
        """
        t_new, q_new = getattr(self, "_sample", (self.now(), self._q()))
        self.mirror_to(t_new, q_new, self.drives_enabled)

    def mirror_to(self, t_new: float, q_new, drives: bool, max_steps: int = 50) -> None:
        """Step the twin to plant time ``t_new`` and positions ``q_new`` (rad), at most
        ``max_steps`` steps at a time, then set its drives to ``drives``; forward its events.
        (:meth:`_mirror` passes what the last STATUS said; a judge that knows better, the
        campaign on the simulated firmware, passes the simulator's truth.)"""
        twin = self.twin
        h = twin.options.step_s
        q_new = np.array(q_new, dtype=float)
        q_old = getattr(self, "_twin_q", None)
        if q_old is None:
            q_old = q_new
            self._twin_t = t_new
        elif t_new - self._twin_t < _MIRROR_MIN_S and twin.drives_enabled == drives:
            return
        n = max(1, int(round((t_new - self._twin_t) / h)))
        n = min(n, max_steps)
        for k in range(1, n + 1):
            twin.q = q_old + (q_new - q_old) * (k / n)
            twin.qd = (q_new - q_old) / (n * h)
            twin.advance(h)
        self._twin_t += n * h
        if abs(t_new - self._twin_t) > 1.0:     # fell far behind: resynchronise
            self._twin_t = t_new
        self._twin_q = q_new
        if self.sim is not None:              # the twin's cell drives the emulated HX711
            from ..hardware.sim_host import newtons_to_counts
            counts = newtons_to_counts(twin.load_reading().newtons)
            if counts != self._hx_counts:
                self._hx_counts = counts
                self.sim.ctl(f"hx711 {counts}")
        # the motion above was measured before the drives changed state (a halt stops the
        # steps first): the twin's drives follow after it
        if twin.drives_enabled != drives:
            (twin.enable_drives if drives else twin.disable_drives)()
        for ev in twin.events():
            if ev.name.startswith("move_"):
                continue
            if self.sim is not None and ev.name in ("estop_pressed", "estop_released"):
                # the twin's person presses the real button: the firmware's A0 abort pin;
                # the firmware's ESTOP event and STATUS flag then report it, as on the arm
                self.sim.press_abort(ev.name == "estop_pressed")
                continue
            self._emit(ev.name, **dict(ev.data))

    def _q(self):
        st = self._status
        steps = [st[f"pos{i}"] for i in range(4)] if st else [0, 0, 0, 0]
        return steps_to_angles(np.array(steps), self.arm)

    def _poll(self):
        t_send = self.now()
        try:
            st = self.link.command(Command.STATUS)
            self._link_ok = True
        except LinkError as exc:
            self._link_ok = False
            self._emit("link_lost", error=str(exc))
            self._end_move("move_stopped", reason="link lost")
            if self._status is None:
                raise
            return self._status
        # when the firmware read its counters: right after the request arrived (lockstep:
        # 7 bytes on the line), or the middle of the exchange on the arm
        t = t_send + _STATUS_LATENCY_S if self.sim is not None else 0.5 * (t_send + self.now())
        pin = bool(st["flags"] & Flag.ESTOP_PIN)
        if pin and not self._estop_seen:
            # the ESTOP event may have been lost (a corrupted frame): STATUS says it too
            self._on_estop_pin()
        elif not pin and self._estop_seen and self._status is not None:
            self._estop_seen = False
            self._emit("estop_released", source="pin")
        m = self._move
        st["stop_seen"] = bool(m is not None and m["stopping"])
        self._status = st
        q = self._q()
        if self._q_prev is not None and t > self._q_prev[0]:
            self._qd = (q - self._q_prev[1]) / (t - self._q_prev[0])
        self._q_prev = (t, q)
        self._sample = (t, q)
        return st

    def _on_estop_pin(self):
        self._estop_seen = True
        self._emit("estop_pressed", source="pin")
        self._end_move("move_stopped", reason="estop")

    def _safe(self, cmd) -> bool:
        """Send ``cmd``; a failing link is reported (link_lost), never raised."""
        try:
            self.link.command(cmd)
            return True
        except LinkError as exc:
            self._link_ok = False
            self._emit("link_lost", error=str(exc))
            return False

    def _emit(self, name, **data):
        self._events.append(PlantEvent(name, self.now(), data))

    def _end_move(self, name, **data):
        m, self._move = self._move, None
        if m is not None:
            self._emit(name, move_id=m["id"], tag=m["tag"], **data)

    def _cancel_current(self):
        # a dead link is reported at once (link_lost), not waited out command by command
        if self._safe(Command.STOP):
            deadline = self.now() + 5.0
            while self.now() < deadline:
                st = self._poll()
                if st["state"] != State.MOVING or not self._link_ok:
                    break
                self._kick()
                self._pass(0.01)
        self._drop_fw_events(Event.MOVE_DONE)
        self._end_move("move_cancelled")

    def _on_fw_event(self, ev):           # reader thread
        with self._ev_lock:
            self._fw_events.append(ev)

    def _drop_fw_events(self, kind):
        with self._ev_lock:
            self._fw_events = [e for e in self._fw_events if e.kind != kind]

    def _pump(self):
        with self._ev_lock:
            evs, self._fw_events = self._fw_events, []
        self._pump_events(evs)
        # A STOP drops the queued MOVEs of a multi-MOVE trajectory: the MOVE_DONE of its last
        # MOVE never comes.  The stop is over when the firmware is at rest with nothing queued.
        m, st = self._move, self._status
        if (m is not None and m["stopping"] and st is not None and st.get("stop_seen")
                and st["state"] != State.MOVING and st["queue"] == 0):
            self._end_move("move_stopped", reason="stop")

    def _pump_events(self, evs):
        for ev in evs:
            f = ev.fields
            if ev.kind == Event.MOVE_DONE:
                m = self._move
                if m is not None and f["id"] == m["fw_id"]:
                    self._end_move("move_stopped" if m["stopping"] else "move_done",
                                   **({"reason": "stop"} if m["stopping"] else {}))
            elif ev.kind == Event.ESTOP:
                if f["source"] == Alarm.ESTOP_PIN:
                    if not self._estop_seen:
                        self._on_estop_pin()
                else:
                    self._end_move("move_stopped", reason="estop")
            elif ev.kind == Event.HOLD:
                self._emit("hold_pressed", source="pin")
            elif ev.kind == Event.RESUME:
                self._emit("resume_pressed", source="pin")
            elif ev.kind == Event.WATCHDOG:
                self._emit("link_lost", source="firmware watchdog")
                self._end_move("move_stopped", reason="watchdog")
            elif ev.kind == Event.LIMIT_HIT:
                joint = int(f["mask"]).bit_length() - 1
                self._emit("limit", joint=joint, mask=f["mask"])
                self._end_move("move_stopped", reason="limit switch")
            elif ev.kind == Event.FAULT:
                if f["code"] == Alarm.LOADCELL:
                    self._cell_dead = True
                self._emit("fault", code=enum_name(Alarm, f["code"]))
                self._end_move("move_stopped", reason="fault")
            elif ev.kind == Event.BOOT:
                self._emit("controller_reset", cause=f["cause"])
                self._emit("link_lost", source="controller reset")
                self._end_move("move_stopped", reason="controller reset")
