"""Joint trajectories, synchronised trapezoidal profiles, Cartesian lines, steps.

* :class:`JointTrajectory` is the one trajectory type of the project: knot
  times (N,), DH joint angles q (N, 4) and velocities qd (N, 4); ``sample(t)``
  interpolates with cubic Hermite segments (exact for the profiles built here
  at their knots, and C¹ between them).
* :func:`trapezoid` moves all four joints from ``q0`` to ``q1`` so that they
  start and stop together, each within its speed and acceleration limit
  (the time-optimal profile with a common acceleration phase).
* :func:`cartesian_line` moves the spoon along a straight line at a fixed
  pitch (level by default), with IK at every sample and the timing stretched
  until no joint exceeds its limits.
* :func:`angles_to_steps` / :func:`steps_to_angles` convert absolute DH joint
  angles to absolute motor step counts (counted from the DH zero), with the
  J2 → J3 belt-coupling compensation.  Because every target is rounded from
  the *absolute* angle, and a move is the difference of two absolute targets,
  the rounding error never exceeds half a step however many moves are made.

Examples
--------
>>> import numpy as np
>>> traj = trapezoid(np.zeros(4), np.array([0.5, -0.3, 0.2, 0.0]))
>>> q, qd = traj.sample(traj.duration)
>>> np.allclose(q, [0.5, -0.3, 0.2, 0.0]), np.allclose(qd, 0)
(True, True)
>>> angles_to_steps(np.array([np.pi / 2, np.pi / 2, 0.0, 0.0])).tolist()
[1200, 1000, 200, 0]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import Unreachable
from .kinematics import Arm, default_arm, inverse_many

__all__ = [
    "JointTrajectory", "trapezoid", "trapezoid_timing", "through_poses", "cartesian_line",
    "angles_to_steps", "steps_to_angles", "motor_angles", "move_steps",
]


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """A joint-space trajectory in DH joint angles (rad).

    Parameters
    ----------
    times : ndarray (N,)
        Strictly increasing knot times (s), ``times[0]`` is the start.
    q : ndarray (N, 4)
        Joint angles at the knots.
    qd : ndarray (N, 4), optional
        Joint velocities at the knots; when omitted, finite-difference slopes
        are used (zero at both ends).
    """

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray | None = None

    def __post_init__(self):
        t = np.asarray(self.times, dtype=float).reshape(-1)
        q = np.asarray(self.q, dtype=float)
        if q.ndim != 2 or q.shape[1] != 4 or q.shape[0] != t.shape[0]:
            raise ValueError(f"q must have shape ({t.shape[0]}, 4), found {q.shape}")
        if t.size < 1 or np.any(np.diff(t) <= 0):
            raise ValueError("times must be non-empty and strictly increasing")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            # a NaN (an unreachable IK point, a lost detection) must never reach a motor
            raise ValueError("times and q must be finite numbers, found NaN or infinity")
        if self.qd is None:
            qd = np.zeros_like(q)
            if t.size > 2:
                qd[1:-1] = (q[2:] - q[:-2]) / (t[2:] - t[:-2])[:, None]
        else:
            qd = np.asarray(self.qd, dtype=float)
            if qd.shape != q.shape:
                raise ValueError(f"qd must have shape {q.shape}, found {qd.shape}")
            if not np.all(np.isfinite(qd)):
                raise ValueError("qd must be finite numbers, found NaN or infinity")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "qd", qd)

    @property
    def start(self) -> np.ndarray:
        """Joint angles at the first knot."""
        return self.q[0].copy()

    @property
    def end(self) -> np.ndarray:
        """Joint angles at the last knot."""
        return self.q[-1].copy()

    @property
    def duration(self) -> float:
        """Length in seconds."""
        return float(self.times[-1] - self.times[0])

    def sample(self, t):
        """``(q, qd)`` at time(s) ``t``; held constant outside the knots.

        ``t`` may be a scalar (returns two (4,) arrays) or an array (M,)
        (returns two (M, 4) arrays).
        """
        scalar = np.ndim(t) == 0
        t = np.atleast_1d(np.asarray(t, dtype=float))
        T = self.times
        if T.size == 1:
            q = np.repeat(self.q, t.size, axis=0)
            qd = np.zeros_like(q)
        else:
            tc = np.clip(t, T[0], T[-1])
            k = np.clip(np.searchsorted(T, tc, side="right") - 1, 0, T.size - 2)
            h = (T[k + 1] - T[k])[:, None]
            s = ((tc - T[k])[:, None]) / h
            p0, p1 = self.q[k], self.q[k + 1]
            m0, m1 = self.qd[k] * h, self.qd[k + 1] * h
            s2, s3 = s * s, s * s * s
            q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 \
                + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1
            qd = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0
                  + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h
            outside = (t < T[0]) | (t > T[-1])
            qd[outside] = 0.0
        if scalar:
            return q[0], qd[0]
        return q, qd

    def then(self, other: "JointTrajectory") -> "JointTrajectory":
        """This trajectory followed by ``other`` (shifted to start at the end)."""
        shift = self.times[-1] - other.times[0]
        t = np.concatenate([self.times, other.times[1:] + shift])
        q = np.concatenate([self.q, other.q[1:]])
        qd = np.concatenate([self.qd, other.qd[1:]])
        return JointTrajectory(t, q, qd)


def _limits(arm, scale):
    if not 0 < scale <= 1:
        raise ValueError(f"scale must be in (0, 1], found {scale}")
    return arm.v_max * scale, arm.a_max * scale


def trapezoid_timing(delta, v_max, a_max):
    """Common accel time ``ta`` and duration ``T`` of a synchronised trapezoid.

    Every joint i accelerates for ``ta``, cruises, and decelerates for ``ta``
    with v_i = Δ_i/(T−ta) and a_i = v_i/ta.  The limits |v_i| ≤ V_i and
    |a_i| ≤ A_i give T(ta) = ta + max(k_v, k_a/ta) with k_v = max |Δ_i|/V_i and
    k_a = max |Δ_i|/A_i, minimised in closed form: a triangle (ta = √k_a) when
    k_v ≤ √k_a, else ta = k_a/k_v and T = ta + k_v.
    """
    delta = np.abs(np.asarray(delta, dtype=float))
    kv = float(np.max(delta / v_max))
    ka = float(np.max(delta / a_max))
    if ka <= 0:
        return 0.0, 0.0
    if kv <= np.sqrt(ka):
        ta = float(np.sqrt(ka))
        return ta, 2 * ta
    ta = ka / kv
    return ta, ta + kv


def trapezoid(q0, q1, arm: Arm | None = None, scale: float = 1.0, t0: float = 0.0,
              samples: int = 0) -> JointTrajectory:
    """Synchronised trapezoidal move from ``q0`` to ``q1``.

    Parameters
    ----------
    q0, q1 : array_like (4,)
        Start and goal (DH, rad).
    scale : float
        Fraction of each joint's speed and acceleration limit to use
        (the seed's MoveIt ran at 0.1).
    samples : int
        Knots per phase (at least 8).  Any number is exact: each phase is a
        polynomial of degree ≤ 2, which the cubic Hermite interpolation of
        :meth:`JointTrajectory.sample` reproduces from the knots' positions
        and velocities; more knots only give denser stored output.

    Returns
    -------
    JointTrajectory
        Knots at the phase boundaries and inside the phases, carrying the
        exact positions and velocities of the profile.
    """
    arm = default_arm() if arm is None else arm
    q0 = np.asarray(q0, dtype=float).reshape(4)
    q1 = np.asarray(q1, dtype=float).reshape(4)
    V, A = _limits(arm, scale)
    delta = q1 - q0
    ta, T = trapezoid_timing(delta, V, A)
    if T == 0:
        return JointTrajectory(np.array([t0]), q0[None, :])
    n = max(int(samples), 8)
    ts = np.unique(np.concatenate([np.linspace(0, ta, n + 1), np.linspace(ta, T - ta, n + 1),
                                   np.linspace(T - ta, T, n + 1)]))
    q, qd = _trapezoid_eval(ts, q0, delta, ta, T)
    return JointTrajectory(ts + t0, q, qd)


def _trapezoid_eval(t, q0, delta, ta, T):
    v = delta / (T - ta)
    a = v / ta
    t = np.asarray(t, dtype=float)[:, None]
    acc = t < ta
    dec = t > T - ta
    s_acc = 0.5 * a * t * t
    s_cru = 0.5 * a * ta * ta + v * (t - ta)
    td = np.maximum(T - t, 0.0)
    s_dec = delta - 0.5 * a * td * td
    q = q0 + np.where(acc, s_acc, np.where(dec, s_dec, s_cru))
    qd = np.where(acc, a * t, np.where(dec, a * td, v))
    return q, qd


def through_poses(poses, arm: Arm | None = None, scale: float = 1.0) -> JointTrajectory:
    """Trapezoidal moves through a sequence of joint poses (stop at each)."""
    poses = [np.asarray(p, dtype=float) for p in poses]
    traj = trapezoid(poses[0], poses[1], arm, scale)
    for a, b in zip(poses[1:-1], poses[2:]):
        traj = traj.then(trapezoid(a, b, arm, scale))
    return traj


def cartesian_line(p0, p1, pitch: float = 0.0, elbow: str = "up", arm: Arm | None = None,
                   scale: float = 1.0, v_lin: float = 0.05, a_lin: float = 0.1,
                   samples: int = 100) -> JointTrajectory:
    """Straight-line spoon move from ``p0`` to ``p1`` at a fixed pitch.

    The path parameter follows a trapezoid in Cartesian space (``v_lin`` m/s,
    ``a_lin`` m/s²); the joint angles come from IK at ``samples`` points and
    the timing is stretched until every joint is within ``scale`` × its
    speed and acceleration limits.

    Raises
    ------
    Unreachable
        When a point of the line is out of reach or outside the joint limits
        on the chosen elbow branch.
    """
    arm = default_arm() if arm is None else arm
    p0 = np.asarray(p0, dtype=float).reshape(3)
    p1 = np.asarray(p1, dtype=float).reshape(3)
    V, A = _limits(arm, scale)
    length = float(np.linalg.norm(p1 - p0))
    s = np.linspace(0.0, 1.0, samples + 1)
    pts = p0 + s[:, None] * (p1 - p0)
    q, ok = inverse_many(pts, pitch, elbow, arm)
    if not np.all(ok):
        k = int(np.argmin(ok))
        raise Unreachable(
            f"the line {np.round(p0, 4).tolist()} -> {np.round(p1, 4).tolist()} m leaves the "
            f"workspace (elbow {elbow}) at {np.round(pts[k], 4).tolist()} m",
            reason="out of reach" if np.isnan(q[k]).any() else "joint limit")
    q = np.unwrap(q, axis=0)
    if length == 0:
        return JointTrajectory(np.array([0.0]), q[:1])
    ta, T = trapezoid_timing(np.array([length]), np.array([v_lin]), np.array([a_lin]))
    for _ in range(20):
        t = _path_times(s, ta, T)
        qd_s = np.gradient(q, s, axis=0)  # dq/ds
        sdot = np.gradient(s, t) if t.size > 1 else np.zeros_like(s)
        qd = qd_s * sdot[:, None]
        qdd = np.gradient(qd, t, axis=0)
        rv = float(np.max(np.abs(qd) / V))
        ra = float(np.max(np.abs(qdd) / A))
        stretch = max(rv, np.sqrt(ra))
        if stretch <= 1.0 + 1e-9:
            break
        ta, T = ta * stretch * 1.01, T * stretch * 1.01
    qd[0] = qd[-1] = 0.0
    return JointTrajectory(t, q, qd)


def _path_times(s, ta, T):
    """Invert the unit trapezoid s(t) (0→1 in T, accel time ta) at the given s."""
    v = 1.0 / (T - ta)
    a = v / ta
    s_a = 0.5 * a * ta * ta
    t = np.where(s <= s_a, np.sqrt(2 * np.maximum(s, 0) / a),
                 np.where(s >= 1 - s_a, T - np.sqrt(2 * np.maximum(1 - s, 0) / a),
                          ta + (s - s_a) / v))
    return np.maximum.accumulate(t + np.arange(t.size) * 1e-12)


# ----------------------------------------------------------------- steps ---

def motor_angles(q, arm: Arm | None = None):
    """Angles (..., 4) the motors must turn through (in joint units, rad).

    Equal to ``q`` except on the coupling's target joint, which gets
    ``ratio × q[source]`` added: turning J2 drags J3 through the belt, and
    the motor compensates.
    """
    arm = default_arm() if arm is None else arm
    src, dst, ratio = arm.coupling
    m = np.array(q, dtype=float, copy=True)
    m[..., dst] = m[..., dst] + ratio * m[..., src]
    return m


def angles_to_steps(q, config: Arm | None = None):
    """Absolute DH joint angles (..., 4) → absolute motor steps (..., 4), int64.

    Steps count from the DH zero pose.  ``config`` is the :class:`Arm` (its
    ``steps_per_rev`` and coupling); the default is ``models/arm.yaml``.
    """
    arm = default_arm() if config is None else config
    m = motor_angles(q, arm)
    return np.rint(m * arm.steps_per_rev / (2 * np.pi)).astype(np.int64)


def steps_to_angles(steps, config: Arm | None = None):
    """Absolute motor steps (..., 4) → DH joint angles (..., 4), undoing the coupling."""
    arm = default_arm() if config is None else config
    src, dst, ratio = arm.coupling
    m = np.asarray(steps, dtype=float) * (2 * np.pi) / arm.steps_per_rev
    q = m.copy()
    q[..., dst] = m[..., dst] - ratio * m[..., src]
    return q


def move_steps(q_from, q_to, config: Arm | None = None):
    """Relative step counts (4,) of one move, as the difference of absolute targets.

    Summing the moves of any sequence gives exactly ``angles_to_steps`` of the
    final pose: no drift accumulates.
    """
    return angles_to_steps(q_to, config) - angles_to_steps(q_from, config)
