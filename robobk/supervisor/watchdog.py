"""A watchdog that stops the robot when the control loop goes quiet.

On hardware the supervisor's loop must run every control period; if it
stalls (a hung detector, a blocked serial write), nothing would stop the arm
but the firmware's own watchdog.  :class:`Watchdog` adds a host-side layer: a
thread that posts the emergency label to the supervisor's queue — which any
thread may do, and which pre-empts everything queued — when :meth:`kick` has
not been called for ``timeout_s`` on ``clock`` (the host's monotonic clock by
default; :func:`robobk.meal.assemble` gives it the plant's clock, so a simulated
meal is judged on its simulated time).  A kick after a trip re-arms it.

The chain (:func:`robobk.meal.assemble`): the supervisor kicks its watchdog at
every step (:meth:`~robobk.supervisor.Supervisor.step`, which starts it at the
first), and a plant on the firmware gates its link's heartbeat on
:meth:`alive`; so a hung loop gets its u8 from here and, as its heartbeats stop,
the firmware's watchdog disables the drives 250 ms after the last frame.

Examples
--------
>>> import time
>>> from petri import Net, Place, Transition
>>> net = Net("n", [Place("run"), Place("stop")],
...           [Transition("e", "u8", ["run"], ["stop"])], initial={"run": 1})
>>> from robobk.supervisor import Supervisor, SupervisorConfig
>>> sup = Supervisor(net, config=SupervisorConfig(strict_bindings=False))
>>> with Watchdog(sup, timeout_s=0.02) as wd:
...     time.sleep(0.1)
>>> _ = sup.process(); sup.place, wd.tripped
('stop', True)
"""

from __future__ import annotations

import threading
import time

__all__ = ["Watchdog"]


class Watchdog:
    """Post ``supervisor.config.emergency_label`` when not kicked for ``timeout_s``."""

    def __init__(self, supervisor, timeout_s: float = 0.2, clock=time.monotonic):
        if not timeout_s > 0:
            raise ValueError(f"timeout_s must be > 0, found {timeout_s}")
        self.supervisor = supervisor
        self.timeout_s = timeout_s
        self.clock = clock
        self.tripped = False        # it has fired (at least once)
        self.started = False
        self._armed = True
        self._last = clock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="robobk-watchdog", daemon=True)

    def kick(self) -> None:
        """The loop is alive (call once per control period); re-arms a tripped watchdog."""
        self._last = self.clock()
        self._armed = True

    def alive(self) -> bool:
        """The loop kicked within ``timeout_s`` (true before :meth:`start`: no loop runs
        yet to hang).  A link's heartbeat is gated on this."""
        return not self.started or self.clock() - self._last < self.timeout_s

    def start(self) -> "Watchdog":
        self._last = self.clock()
        self.started = True
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

    def _run(self):
        period = self.timeout_s / 4
        while not self._stop.wait(period):
            quiet = self.clock() - self._last
            if quiet >= self.timeout_s and self._armed:
                self._armed = False
                self.tripped = True
                self.supervisor.post(self.supervisor.config.emergency_label, source="watchdog",
                                     data={"quiet_s": round(quiet, 4)})
