"""``IdealPlant``: perfect steppers and no world, for fast runs of the supervisor.

Joints follow every trajectory exactly, nothing stalls or collides, there is
no camera unless a ``frame_source(t, q)`` supplies frames.  It implements the
whole :class:`~robobk.plants.Plant` protocol, so it exercises the supervisor's
bindings, timers and log at the speed of Python, and it lets tests and
benchmarks raise events of their own with :meth:`IdealPlant.inject`.

Examples
--------
>>> import numpy as np
>>> from robobk.motion import trapezoid
>>> p = IdealPlant()
>>> mid = p.move(trapezoid(np.zeros(4), np.array([0.2, 0.0, 0.0, 0.0])))
>>> p.advance(5.0)
>>> [e.name for e in p.events()], round(float(p.joint_state().q[0]), 6)
(['move_done'], 0.2)
"""

from __future__ import annotations

import numpy as np

from .base import CameraFrame, PlantEvent, SimulatedDrives

__all__ = ["IdealPlant", "truth_frames"]


class IdealPlant(SimulatedDrives):
    """See the module notes."""

    n_joints = 4

    def __init__(self, q0=None, step_s: float = 0.01, frame_source=None):
        self.t = 0.0
        self.step_s = step_s
        self.q = np.zeros(4) if q0 is None else np.array(q0, dtype=float)
        self.qd = np.zeros(4)
        self._drives = True
        self._move = None
        self._seq = 0
        self._events: list[PlantEvent] = []
        self.frame_source = frame_source
        self.estops = 0
        self.stops = 0

    def now(self) -> float:
        return self.t

    def advance(self, dt: float) -> None:
        n = max(1, int(round(dt / self.step_s)))
        for _ in range(n):
            self.t += self.step_s
            m = self._move
            if m is None or not self._drives:
                self.qd = np.zeros(4)
                continue
            tau = self.t - m["t0"]
            q, qd = m["traj"].sample(m["traj"].times[0] + tau)
            self.q, self.qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
            if tau >= m["traj"].duration - 1e-12:
                self._move = None
                self.qd = np.zeros(4)
                self._emit("move_done", move_id=m["id"], tag=m["tag"])

    def move(self, trajectory, *, tag=None) -> int:
        self._seq += 1
        if not self._drives:
            self._emit("move_rejected", move_id=self._seq, tag=tag, reason="drives disabled")
            return self._seq
        if self._move is not None:
            self._emit("move_cancelled", move_id=self._move["id"], tag=self._move["tag"])
        self._move = dict(traj=trajectory, t0=self.t, id=self._seq, tag=tag)
        return self._seq

    def stop(self) -> None:
        self.stops += 1
        self._halt("stop")

    def estop(self) -> None:
        self.estops += 1
        super().estop()

    def camera_frame(self):
        if self.frame_source is None:
            return None
        return self.frame_source(self.t, self.q)

    def inject(self, name: str, **data) -> None:
        """Raise a plant event as the hardware would (a button, a fault)."""
        self._emit(name, **data)

    def snapshot(self) -> dict:
        return {"t": round(self.t, 6), "q": [round(float(x), 6) for x in self.q],
                "drives": self._drives, "moving": self._move is not None}

    def close(self) -> None:
        pass

    def _halt(self, why):
        if self._move is not None:
            self._emit("move_stopped", move_id=self._move["id"], tag=self._move["tag"], reason=why)
        self._move = None
        self.qd = np.zeros(4)


def truth_frames(face=True, portions=10):
    """A ``frame_source`` whose ground truth always shows food and (optionally) a centred face."""

    def source(t, q):
        truth = {"portions": portions, "bowl_visible": True, "spoon_loaded": True,
                 "mouth_visible": face, "mouth_px": (320.0, 240.0) if face else None,
                 "mouth_distance_m": 0.17, "mouth_W": (0.2474, 0.0, 0.30)}
        return CameraFrame(t, None, truth)

    return source
