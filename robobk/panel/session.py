"""One meal served to the web: the supervisor's loop in a thread, its state, its commands.

:class:`PanelSession` owns an assembled meal (the supervisor, its plant and the feeding
actions) and runs the control loop in a background thread, paced so that a simulated
plant's time follows the wall clock (times ``time_scale``; a hardware plant paces itself).
Every other thread only *posts* events (:meth:`PanelSession.command`) and reads the
latest published :meth:`PanelSession.state`; the supervisor is touched by the loop thread
alone.  A command is an event through the net: its answer is the supervisor's own record
(``fire``, or ``reject`` with the reason).

The loop also keeps the heartbeat rule: while the marked place is one of the panel's
near-face places and the controlling client has been silent longer than the timeout, it
posts the pause signal (source ``panel:heartbeat``).

Examples
--------
>>> from robobk.panel.assembly import assemble
>>> s = PanelSession(assemble(plant="ideal", bites=1), time_scale=50.0)
>>> s.start()
>>> s.command("u1")["kind"], s.wait_for(lambda st: st["place"] == "X1", 10.0)
('fire', True)
>>> s.command("u6")["reason"]
'not enabled'
>>> s.shutdown()["final_place"]
'X8'
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from typing import Callable

import numpy as np

from .config import PanelConfig, load_panel_config
from .control import ControlSeat, HeartbeatWatch

__all__ = ["PanelSession", "place_words"]

#: the feeding net's signal for "Move away from the mouth" (X5, X6 -> X7, no bite counted)
MOVE_AWAY = "move_away"

RESULTS_KEPT = 512


def place_words(net, place: str) -> str:
    """The place in words: its description up to the first colon (``"moving to the face"``)."""
    try:
        desc = net.place(place).description or ""
    except (KeyError, ValueError, AttributeError):
        return ""
    return desc.split(":", 1)[0].strip()


def _why(ev: dict) -> str:
    """Who or what posted the event that led here, in words (for a pause or a stop)."""
    src, data = str(ev.get("source", "")), ev.get("data") or {}
    if src == "panel:heartbeat":
        return ("the screen in control let go of the arm" if data.get("released") else
                "the screen in control stopped answering (closed, asleep or out of reach)")
    if src.startswith("user:"):
        return "a person pressed it on a screen"
    if src.startswith("plant:"):
        return "the arm reported " + src.split(":", 1)[1].replace("_", " ")
    if src.startswith("timeout:"):
        return "a step took too long (" + src.split(":", 1)[1] + ")"
    if src.startswith(("action:", "action_error:")):
        return str(data.get("reason") or "the robot's own check")
    if src == "panel:shutdown":
        return "the panel was shut down"
    return src


class PanelSession:
    """See the module notes.

    Parameters
    ----------
    asm : robobk.panel.assembly.Assembly
        The supervisor, its plant, the meal and the mode.
    config : PanelConfig or None
        ``models/panel.yaml`` by default.
    time_scale : float
        Simulated seconds per wall second (a simulated plant only).
    """

    def __init__(self, asm, config: PanelConfig | None = None, time_scale: float = 1.0):
        self.asm = asm
        self.sup = asm.supervisor
        self.net = self.sup.net
        self.config = config or load_panel_config(net=self.net)
        self.time_scale = float(time_scale)
        self.seat = ControlSeat()
        self._heartbeat = HeartbeatWatch(self.config.heartbeat, self.seat)
        self._lock = threading.Lock()
        self._results: OrderedDict[int, dict] = OrderedDict()
        self._waiters: dict[int, threading.Event] = {}
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._thread: threading.Thread | None = None
        self._subscribers: list[Callable[[dict], None]] = []
        self._state: dict = {}
        self._state_seq = 0
        self._last_refusal: dict | None = None
        self._why = ""                      # what led to the current place, in words
        self._last_fire_wall: float | None = None
        self._view = (0, None, None, None)   # (frame number, frame, its detections, joints)
        self._frame_wall = 0.0
        self._watched = time.monotonic()  # when the page last asked for a frame
        self._published_at = 0.0
        self._error: str | None = None
        self.summary: dict | None = None
        self._calls: list = []            # (fn, done event, result box) for the loop thread
        self._bite_place, self._bite_signal = self._find_bite_place()
        # where the page says why the arm is there: the stop and the pause (their actions)
        self._explained = {p for p, a in self.sup.bindings.items()
                           if a in ("emergency_stop", "hold_for_confirmation")}
        self._home_place = next((p for p, a in self.sup.bindings.items() if a == "park"), None)
        self.sup.add_listener(self._on_record)
        self._publish(force=True)

    # ------------------------------------------------------------------ lifecycle
    @classmethod
    def launch(cls, factory: Callable[[], object], config: PanelConfig | None = None,
               time_scale: float = 1.0) -> "PanelSession":
        """Build the assembly with ``factory()`` *in* the loop thread, then run the loop there.

        A plant may be bound to the thread that made it (the Drake camera renders through an
        OpenGL context current in that thread only), so the plant is built, stepped and
        rendered in one thread.  An error of ``factory`` (bad input) is raised here.
        """
        box: dict = {}
        ready = threading.Event()

        def target():
            try:
                box["s"] = cls(factory(), config, time_scale)
            except BaseException as exc:      # handed to the caller's thread
                box["e"] = exc
                ready.set()
                return
            ready.set()
            box["s"]._run()

        th = threading.Thread(target=target, name="robobk-panel-loop", daemon=True)
        th.start()
        ready.wait()
        if "e" in box:
            raise box["e"]
        box["s"]._thread = th
        return box["s"]

    def start(self) -> None:
        """Start the control loop thread (for a plant not bound to its making thread)."""
        self._thread = threading.Thread(target=self._run, name="robobk-panel-loop", daemon=True)
        self._thread.start()

    def shutdown(self, reason: str = "the panel was stopped", timeout: float = 10.0) -> dict:
        """End the meal safely: the stop signal through the net (drives off), then close.

        Returns a small summary (final place, drives, bites, log).
        """
        if self.summary is not None:
            return self.summary
        stop = self.config.stop_signal
        if self._thread is not None and self._thread.is_alive():
            self.command(stop, source="panel:shutdown", data={"reason": reason}, timeout=timeout)
            self._stop.set()
            self._wake.set()
            self._thread.join(timeout)
        else:
            self.sup.post(stop, source="panel:shutdown", data={"reason": reason})
            self.sup.process()
        plant = self.asm.plant
        try:
            plant.stop()
            plant.disable_drives()
        finally:
            self.sup.close()
            self.asm.close()
        self.summary = {"final_place": self.sup.place, "drives_enabled": plant.drives_enabled,
                        "bites_delivered": self.asm.meal.bites_delivered,
                        "log": self.asm.log_path, "error": self._error}
        return self.summary

    # ------------------------------------------------------------------ commands
    def command(self, signal: str, source: str = "user:web", data=None,
                timeout: float = 5.0) -> dict:
        """Post ``signal`` and wait for the supervisor's answer (its log record).

        A record has ``kind`` ``fire`` (with ``transition``) or ``reject`` (with
        ``reason``); ``{"kind": "timeout"}`` when the loop did not answer in time.
        """
        ev = self.sup.post(signal, source=source, data=data)
        self._wake.set()
        with self._lock:
            rec = self._results.get(ev.seq)
            if rec is not None:
                return rec
            waiter = self._waiters[ev.seq] = threading.Event()
        waiter.wait(timeout)
        with self._lock:
            self._waiters.pop(ev.seq, None)
            return self._results.get(ev.seq) or {"kind": "timeout", "event": {"signal": signal,
                                                                              "source": source}}

    def done_eating(self, source: str = "user:web", data=None) -> dict:
        """End the meal ("Done eating"): no more bites; post the panel's ``done_eating``
        signals for the current place in turn (the arm moves away and parks).  The last
        record, or ``{"kind": "reject", "reason": "not offered"}`` where it is not offered."""
        table = self.config.done_eating
        place = self.sup.place
        if place not in table:
            return {"kind": "reject", "reason": "not offered", "event": {"signal": "done"}}

        def end():
            self.asm.meal.ended = True
            self._publish(force=True)
        self.in_loop(end)
        rec = {"kind": "fire", "event": {"signal": "done", "source": source}, "marking": None}
        for sig in table[place]:
            rec = self.command(sig, source, {**(data or {}), "done": True})
            if rec.get("kind") != "fire":
                break
        return rec

    def before_start(self, signal: str) -> bool:
        """A finished meal begins again when the person starts one (bites from zero);
        True when it did.  Call it before posting ``signal``."""
        start = self.sup.config.event_signals.get("start_requested", "u1")
        meal = self.asm.meal
        if signal != start or self.sup.place != self._home_place or not meal.finished:
            return False
        self.in_loop(meal.new_meal)
        return True

    def in_loop(self, fn: Callable[[], object], timeout: float = 5.0):
        """Run ``fn()`` in the loop thread between two steps and return its result.

        For what touches the meal or the log (settings, the panel's own records): the
        supervisor and its log are the loop thread's alone.
        """
        if self._thread is None or not self._thread.is_alive():
            return fn()
        done, box = threading.Event(), {}
        with self._lock:
            self._calls.append((fn, done, box))
        self._wake.set()
        if not done.wait(timeout):
            raise TimeoutError("the supervisor's loop did not answer in time")
        if "error" in box:
            raise box["error"]
        return box.get("result")

    def note(self, what: str, **fields) -> None:
        """A ``panel`` record in the supervisor's log (a refused click, a settings change)."""
        self.in_loop(lambda: self.sup.log.write("panel", self.sup.now(), what=what, **fields))

    def _run_calls(self) -> None:
        with self._lock:
            calls, self._calls = self._calls, []
        for fn, done, box in calls:
            try:
                box["result"] = fn()
            except Exception as exc:      # handed back to the caller's thread
                box["error"] = exc
            done.set()

    def _on_record(self, kind: str, rec: dict) -> None:
        ev = rec.get("event") or {}
        if kind == "fire":
            self._last_fire_wall = time.time()
            self._why = _why(ev)
            if (self._bite_place is not None and ev.get("signal") == self._bite_signal
                    and rec.get("transition") in self._bite_transitions
                    and not (ev.get("data") or {}).get("done")      # "done eating": no bite
                    and str(ev.get("source", "")).startswith(("user:", "plant:"))):
                meal = self.asm.meal      # the person said so: the bite is taken
                meal.bites_delivered += 1
                meal.bite_times.append(self.sup.now())
        if kind == "reject" and str(ev.get("source", "")).startswith(("user:", "panel:")):
            self._last_refusal = {"signal": ev.get("signal"), "source": ev.get("source"),
                                  "reason": rec.get("reason"), "place": self.sup.place,
                                  "message": self.refusal_message(rec)}
        elif kind == "fire":          # the place changed: what was refused may be offered now
            self._last_refusal = None
        seq = ev.get("seq")
        if seq is not None:
            with self._lock:
                self._results[seq] = {"kind": kind, **rec}
                while len(self._results) > RESULTS_KEPT:
                    self._results.popitem(last=False)
                w = self._waiters.get(seq)
            if w is not None:
                w.set()
        self._publish(force=True)

    def refusal_message(self, rec: dict) -> str:
        """Why a command was refused, in words ("Pause is not possible now: Take the bite")."""
        ev = rec.get("event") or {}
        sig, place = ev.get("signal"), self.sup.place
        name = next((c.name for c in self.config.controls if c.signal_in(place) == sig),
                    None) or next((c.name for c in self.config.controls if sig in c.signals),
                                  str(sig))
        reason = rec.get("reason")
        now = self.screen(place)["say"]
        if reason == "not enabled":
            return f"{name} is not possible now: {now}."
        if reason == "halted":
            return f"{name} is not possible: the robot stopped itself after a fault; restart it."
        return f"{name} was not done: {reason}."

    def screen(self, place: str | None = None) -> dict:
        """What the page says now: ``{"say", "next"}`` (:class:`~robobk.panel.config.Screen`)."""
        place = self.sup.place if place is None else place
        sc = self.config.screens.get(place)
        if sc is None:
            return {"say": place_words(self.net, place) or place, "next": ""}
        meal = self.asm.meal
        say = sc.say
        if sc.mouth_open and self.asm.mouth_open:
            say = sc.mouth_open
        if sc.finished and meal.finished and meal.bites_delivered + int(meal.ended) > 0:
            say = f"{sc.finished}: {meal.bites_delivered} of {meal.bites} bites"
        if sc.moving and self.asm.plant.joint_state().moving:
            say = sc.moving
        return {"say": say, "next": sc.next,
                "why": self._why if place in self._explained else ""}

    def _find_bite_place(self):
        """The place bound to ``hold_for_bite`` and the signal that leaves it (the bite taken)."""
        self._bite_transitions = set()
        for place, action in self.sup.bindings.items():
            if action in ("hold_for_bite", "hold_for_bite_mouth"):
                outs = [t for t in self.net.transitions
                        if [p for p, _ in t.inputs] == [place] and t.signal != self.sup.config.emergency_label
                        and t.signal != self.config.heartbeat.signal
                        and t.signal != MOVE_AWAY]          # backing off is no bite
                if len(outs) == 1:
                    self._bite_transitions = {outs[0].name}
                    return place, outs[0].signal
        return None, None

    # ------------------------------------------------------------------ state
    def state(self) -> dict:
        """The latest published state (a fresh dict)."""
        with self._lock:
            return dict(self._state)

    def subscribe(self, fn: Callable[[dict], None]) -> Callable[[], None]:
        """Call ``fn(state)`` (from the loop thread) on every published state; returns unsubscribe."""
        self._subscribers.append(fn)
        return lambda: self._subscribers.remove(fn) if fn in self._subscribers else None

    def wait_for(self, pred: Callable[[dict], bool], timeout: float) -> bool:
        """Wait (wall clock) until ``pred(state)`` holds; for tests and the CLI."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if pred(self.state()):
                return True
            time.sleep(0.01)
        return pred(self.state())

    def enabled_signals(self) -> list[str]:
        sup = self.sup
        labels = sorted({t.signal for t in self.net.transitions})
        return [s for s in labels if sup.enabled_for(s)]

    def controls_state(self, enabled: list[str]) -> dict:
        """Control id → the signal it posts now, or ``None`` when it is not offered."""
        out = {}
        place = self.sup.place
        for c in self.config.controls:
            sig = c.signal_in(place)
            out[c.id] = sig if sig in enabled else None
        return out

    def _build_state(self) -> dict:
        sup, meal = self.sup, self.asm.meal
        place = sup.place
        enabled = self.enabled_signals()
        js = self.asm.plant.joint_state()
        return {
            "place": place,
            "place_words": place_words(self.net, place),
            "screen": self.screen(place),
            "marking": {k: v for k, v in sup.marking_dict().items() if v},
            "bites_delivered": meal.bites_delivered,
            "bites_requested": meal.bites,
            "enabled": enabled,
            "controls": self.controls_state(enabled),
            "mode": self.asm.mode,
            "t": round(sup.now(), 3),
            "moving": bool(js.moving),
            "drives_enabled": bool(js.drives_enabled),
            "halted": sup.halted,
            "refusal": self._last_refusal,
            "controlled": self.seat.current() is not None,   # never who: the id is a secret
            "mouth_open_mode": self.asm.mouth_open,
            "meal_finished": meal.finished,
            "done_eating": place in self.config.done_eating and not meal.ended,
            "fired_wall": self._last_fire_wall,
            "error": self._error,
        }

    def _publish(self, force: bool = False) -> None:
        st = self._build_state()
        with self._lock:
            old = self._state
            changed = {k: v for k, v in st.items() if k not in ("t", "fired_wall")} != {
                k: v for k, v in old.items() if k not in ("t", "fired_wall", "seq", "sent_wall")}
            now = time.monotonic()
            if not (force or changed or now - self._published_at >= 0.25):
                return
            self._state_seq += 1
            st["seq"] = self._state_seq
            st["sent_wall"] = time.time()
            self._state = st
            self._published_at = now
        for fn in list(self._subscribers):
            try:
                fn(dict(st))
            except Exception:     # a broken subscriber never stops the arm's loop
                pass

    # ------------------------------------------------------------------ camera
    def camera_frame(self):
        """The latest camera frame the loop took (``None`` without a camera)."""
        return self._view[1]

    def camera_view(self):
        """``(seq, frame, detections, q)``: the latest frame the loop took, its number, the
        detections the actions' vision made of *that* frame (``None``: vision looked at
        another frame, or the page shows a source the actions do not see) and the joints the
        arm reported with it.  Asking is watching: the loop takes frames only while someone
        asked within the last second (a render costs; nobody watching, none is made for the
        page)."""
        self._watched = time.monotonic()
        return self._view

    @property
    def stopped(self) -> bool:
        """The session has been shut down (its loop no longer runs)."""
        return self._stop.is_set()

    def camera_perception(self):
        """The actions' perception when it sees through vision on the camera the page shows
        (its target rule judges the page's faces), else ``None``."""
        return getattr(self.asm.meal, "perception", None) if self._actions_vision() is not None \
            else None

    def _actions_vision(self):
        if getattr(self.asm, "camera", None) is not None:
            return None
        return getattr(getattr(self.asm.meal, "perception", None), "vision", None)

    def _grab_frame(self) -> None:
        """Take a frame with its detections, in the loop's thread: the actions' vision has
        looked (or not) at the plant's frame already.  The plant renders at its own camera
        rate (``camera.FPS`` under the panel) whenever a frame is due; a ``--camera`` source
        is read at most ``camera.FPS`` times a second."""
        from .camera import FPS, perceived

        now = time.monotonic()
        if now - self._watched > 1.0:
            return
        src = getattr(self.asm, "camera", None)
        if src is not None:                      # --camera: the page shows that source
            if now - self._frame_wall < 1.0 / FPS:
                return
            self._frame_wall = now
            f = src.read()
            if f is not None and not (self._view[1] is not None and f.time == self._view[1].time):
                self._view = (self._view[0] + 1, f, None, None)
            return
        f = self.asm.plant.camera_frame()
        seq, last = self._view[:2]
        same = f is not None and last is not None and f.time == last.time
        if not same:                             # a new exposure: a new frame number
            seq += 1
        v = self._actions_vision()
        det = perceived(v, f, seq) if v is not None else None
        if same:
            f = last                             # vision may have looked at it since
        elif f is not None and getattr(f, "image", None) is not None:
            import dataclasses
            f = dataclasses.replace(f, image=f.image.copy())
        q = np.array(self.asm.plant.joint_state().q, float)   # the arm's report, with the frame
        self._view = (seq, f, det, q)            # one assignment: read whole by the page

    # ------------------------------------------------------------------ the loop
    def _run(self) -> None:
        sup = self.sup
        paced = self.asm.mode == "sim"
        try:
            sup.process()
            wall0, sim0 = time.monotonic(), sup.now()
            while not self._stop.is_set():
                self._run_calls()
                sup.step()
                self._heartbeat(sup)
                self._grab_frame()
                self._publish()
                if paced:
                    target = wall0 + (sup.now() - sim0) / self.time_scale
                    lag = target - time.monotonic()
                    if lag < -0.5:          # the simulator cannot keep up: re-anchor, never burst
                        wall0, sim0 = time.monotonic(), sup.now()
                    elif lag > 0:
                        self._wake.wait(lag)
                        self._wake.clear()
        except Exception as exc:     # the loop died: stop the robot, say why on the page
            self._error = f"{type(exc).__name__}: {exc}"
            try:
                self.asm.plant.estop()
            finally:
                self._publish(force=True)
        else:
            sup.process()
            self._run_calls()
            self._publish(force=True)
