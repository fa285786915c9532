"""How SerialPlant turns a joint trajectory into firmware MOVEs (see its module notes).

:func:`plain_trapezoid_cruise` recognises a synchronised trapezoid (one MOVE, cruising as the
trapezoid does); :func:`segment_caps` gives each knot-to-knot segment of any other
trajectory a cruise cap under which neither the motors nor the spoon go faster than the
trajectory anywhere inside it.

Examples
--------
>>> import numpy as np
>>> from robobk.kinematics import default_arm
>>> from robobk.motion import trapezoid
>>> arm = default_arm()
>>> tr = trapezoid(np.zeros(4), np.array([0.2, 0.1, 0.0, 0.0]), arm, 0.5)
>>> cruise = plain_trapezoid_cruise(tr.q, tr.times - tr.times[0], arm)
>>> 0 < cruise < tr.duration
True
"""

from __future__ import annotations

import numpy as np

from ..motion import angles_to_steps, motor_angles, steps_to_angles

__all__ = ["segment_caps", "plain_trapezoid_cruise"]


def segment_caps(q, t, bounds, arm) -> list[float]:
    """Per segment ``bounds[j]..bounds[j+1]`` of the knots, the cruise cap (steps/s,
    Euclidean as the firmware's path speed) under which the firmware's straight run
    between the two knots is nowhere faster than the trajectory inside that segment.

    Two bounds, the lower one wins: the slowest step-space speed of the trajectory in
    the segment, measured on the exact (unrounded) motor angles; and the slowest spoon
    speed in it divided by the most spoon travel per step anywhere on the firmware's
    chord between the knots, so the spoon itself never outruns the trajectory (a
    governed move near the face included).  Sampled step counts must not be rounded:
    between two samples a motor turns less than a step, and the rounded counts read one
    step per sample (as fast as 178.7 steps/s on the retract from the mouth where it
    went 158), so the spoon cruised at 0.036 m/s where the governor allowed 0.03.

    The trajectory's ramps to and from rest (at its ends, or at a waypoint it stops at:
    the speed rising strictly away from the rest) do not count: the firmware accelerates
    from and decelerates to rest by itself, and a ramp is no faster than the speed it
    leads to.  A segment lying wholly in such ramps is capped at the fastest speed the
    trajectory has inside it."""
    from ..kinematics import spoon_position

    steps = motor_angles(q, arm) * (np.asarray(arm.steps_per_rev, float) / (2 * np.pi))
    knots = angles_to_steps(q, arm).astype(float)          # what the MOVEs target
    pos = spoon_position(q, arm)
    dt = np.diff(t)
    ok = dt > 0
    seg_v = np.zeros(len(dt))
    seg_v[ok] = np.linalg.norm(np.diff(steps, axis=0)[ok], axis=1) / dt[ok]
    spoon_v = np.zeros(len(dt))
    spoon_v[ok] = np.linalg.norm(np.diff(pos, axis=0)[ok], axis=1) / dt[ok]
    ramp = _rest_ramps(seg_v)
    u = np.linspace(0.0, 1.0, 17)[:, None]
    out = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        inside = np.arange(a, b)
        sel = inside[(seg_v[inside] > 0) & ~ramp[inside]]
        fastest = len(sel) == 0                 # all ramp: the speed the ramp leads to
        if fastest:
            sel = inside[seg_v[inside] > 0]
        if len(sel) == 0:
            out.append(0.0)
            continue
        pick = np.max if fastest else np.min
        cap = float(pick(seg_v[sel]))
        chord = knots[a] + (knots[b] - knots[a]) * u
        ds = float(np.linalg.norm(knots[b] - knots[a])) / (len(u) - 1)
        if ds > 0:
            per_step = np.linalg.norm(np.diff(spoon_position(steps_to_angles(chord, arm), arm),
                                              axis=0), axis=1).max() / ds
            if per_step > 0:
                cap = min(cap, float(pick(spoon_v[sel])) / per_step)
        out.append(cap)
    return out


def _rest_ramps(v) -> np.ndarray:
    """Which intervals of the speeds ``v`` are ramps to or from rest: from each end, and
    from each interval slower than 1 % of the fastest, the run over which the speed rises
    strictly (a plateau, the governed speed near the face, ends it)."""
    n = len(v)
    ramp = np.zeros(n, dtype=bool)
    if n == 0:
        return ramp
    rests = set(np.flatnonzero(v <= 0.01 * v.max()).tolist()) | {0, n - 1}
    for r in rests:
        ramp[r] = True
        i = r
        while i + 1 < n and v[i + 1] > v[i]:
            i += 1
            ramp[i] = True
        i = r
        while i > 0 and v[i - 1] > v[i]:
            i -= 1
            ramp[i] = True
    return ramp


def plain_trapezoid_cruise(q, t, arm) -> float | None:
    """If this trajectory is a synchronised trapezoid (at any speed scale), its cruise
    time ``T - ta`` (a MOVE of that duration cruises at the trapezoid's speed); else None.

    The scale is found by bisection on the trapezoid's duration; the knots must then
    lie on that trapezoid (a governed trajectory, slowed near the face, does not).
    """
    from ..motion import _limits, trapezoid, trapezoid_timing

    a, b, duration = q[0], q[-1], float(t[-1])
    if float(np.abs(b - a).max()) == 0.0:
        return 0.0
    if trapezoid(a, b, arm).duration > duration * 1.001 + 1e-6:
        return None
    lo, hi = 1e-3, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if trapezoid(a, b, arm, mid).duration > duration:
            lo = mid
        else:
            hi = mid
    ref = trapezoid(a, b, arm, hi)
    qs = ref.sample(np.clip(t, 0.0, ref.duration))[0]
    if float(np.abs(qs - q).max()) >= 1e-3:
        return None
    if hi >= 0.999:
        return 0.0   # at the limits: the firmware's own
    ta, T = trapezoid_timing(b - a, *_limits(arm, hi))
    return T - ta
