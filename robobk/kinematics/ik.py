"""Analytic inverse kinematics: spoon position + spoon pitch → joint angles.

The seed's solution, corrected for the lateral offset D = d₂+d₃+d₄ (0.3 mm)
and for any spoon pitch φ = θ₂+θ₃+θ₄ (the seed assumed φ = 0)::

    ρ² = p_x² + p_y²,   r' = √(ρ² − D²)            (reach in the arm plane)
    θ₁ = atan2(p_y, p_x) − atan2(−D, r')
    r  = r' − a₄ cos φ,  z = p_z − d₁ − a₄ sin φ    (wrist centre)
    cos θ₃ = (r² + z² − a₂² − a₃²) / (2 a₂ a₃)
    θ₂ = atan2(z, r) − atan2(a₃ sin θ₃, a₂ + a₃ cos θ₃)
    θ₄ = φ − θ₂ − θ₃

Elbow ``"up"`` takes θ₃ ≤ 0 (elbow above the shoulder–wrist line), ``"down"``
θ₃ ≥ 0.  Only the "in front of the column" solutions (r' ≥ 0) are returned.
Cost: a handful of numpy ufuncs per call, vectorised over N targets.
"""

from __future__ import annotations

import numpy as np

from ..errors import Unreachable
from .arm import Arm, default_arm

__all__ = ["inverse", "inverse_many", "wrap"]


def wrap(angle):
    """Angles wrapped into (−π, π]."""
    a = np.asarray(angle, dtype=float)
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def inverse_many(positions, pitch=0.0, elbow: str = "up", arm: Arm | None = None,
                 check_limits: bool = True):
    """Vectorised IK.

    Parameters
    ----------
    positions : array_like (N, 3) or (3,)
        Spoon positions in the base frame (m).
    pitch : float or array_like (N,)
        Spoon pitch θ₂+θ₃+θ₄ (rad); 0 keeps the spoon level.
    elbow : {"up", "down"}
    check_limits : bool
        Mark solutions outside the joint limits as not ok.

    Returns
    -------
    q : ndarray (N, 4)
        Joint angles (NaN where out of reach).
    ok : ndarray (N,) of bool
        Reachable and (if ``check_limits``) within the joint limits.
    """
    arm = default_arm() if arm is None else arm
    if elbow not in ("up", "down"):
        raise ValueError(f"elbow must be 'up' or 'down', not {elbow!r}")
    p = np.asarray(positions, dtype=float)
    phi = np.asarray(pitch, dtype=float)
    D = arm.d[1] + arm.d[2] + arm.d[3]
    a2, a3, a4 = arm.a[1], arm.a[2], arm.a[3]
    px, py, pz = p[..., 0], p[..., 1], p[..., 2]
    rho2 = px * px + py * py
    with np.errstate(invalid="ignore"):
        rp = np.sqrt(rho2 - D * D)
        t1 = np.arctan2(py, px) - np.arctan2(-D, rp)
        r = rp - a4 * np.cos(phi)
        z = pz - arm.d[0] - a4 * np.sin(phi)
        c3 = (r * r + z * z - a2 * a2 - a3 * a3) / (2 * a2 * a3)
        reach_ok = (c3 >= -1.0 - 1e-12) & (c3 <= 1.0 + 1e-12) & (rho2 >= D * D)
        c3 = np.clip(c3, -1.0, 1.0)
        t3 = np.arccos(c3)
        if elbow == "up":
            t3 = -t3
        t2 = np.arctan2(z, r) - np.arctan2(a3 * np.sin(t3), a2 + a3 * np.cos(t3))
        t4 = phi - t2 - t3
    q = np.stack(np.broadcast_arrays(wrap(t1), wrap(t2), t3, wrap(t4)), axis=-1)
    q[~reach_ok] = np.nan
    ok = reach_ok
    if check_limits:
        ok = reach_ok & arm.within_limits(np.where(np.isnan(q), 0.0, q))
    return q, ok


def inverse(position, pitch: float = 0.0, elbow: str = "up", arm: Arm | None = None):
    """IK for one target; raises :class:`Unreachable` naming the reason.

    Parameters
    ----------
    position : array_like (3,)
        Spoon position in the base frame (m).
    pitch : float
        Spoon pitch above horizontal (rad); 0 is level.
    elbow : {"up", "down"}

    Returns
    -------
    q : ndarray (4,)

    Raises
    ------
    Unreachable
        ``reason="out of reach"`` when the wrist centre lies outside the
        annulus the upper arm and forearm can span; ``reason="joint limit"``
        naming the joint, its value and its limits.

    Examples
    --------
    >>> import numpy as np
    >>> from robobk.kinematics import spoon_position
    >>> q = inverse([0.25, 0.0, 0.20])
    >>> np.allclose(spoon_position(q), [0.25, 0.0, 0.20])
    True
    """
    arm = default_arm() if arm is None else arm
    p = np.asarray(position, dtype=float).reshape(3)
    q, _ = inverse_many(p, pitch, elbow, arm, check_limits=False)
    if np.any(np.isnan(q)):
        D = arm.d[1] + arm.d[2] + arm.d[3]
        rho = float(np.hypot(p[0], p[1]))
        if rho < abs(D):
            raise Unreachable(
                f"target {np.round(p, 4).tolist()} m is out of reach: it lies {rho * 1000:.2f} mm "
                f"from the base axis, expected at least the arm's lateral offset "
                f"{abs(D) * 1000:.2f} mm", reason="out of reach")
        rp = np.sqrt(max(p[0] ** 2 + p[1] ** 2 - D * D, 0.0))
        r = rp - arm.a[3] * np.cos(pitch)
        z = p[2] - arm.d[0] - arm.a[3] * np.sin(pitch)
        dist = float(np.hypot(r, z))
        lo, hi = abs(arm.a[1] - arm.a[2]), arm.a[1] + arm.a[2]
        raise Unreachable(
            f"target {np.round(p, 4).tolist()} m with pitch {pitch:.3f} rad is out of reach: "
            f"the wrist centre is {dist * 1000:.1f} mm from the shoulder axis, expected "
            f"{lo * 1000:.1f} to {hi * 1000:.1f} mm", reason="out of reach")
    for i in range(4):
        if not (arm.lower[i] - 1e-9 <= q[i] <= arm.upper[i] + 1e-9):
            raise Unreachable(
                f"target {np.round(p, 4).tolist()} m (elbow {elbow}) needs {arm.names[i]} = "
                f"{np.degrees(q[i]):.1f} deg, expected within "
                f"[{np.degrees(arm.lower[i]):.0f}, {np.degrees(arm.upper[i]):.0f}] deg",
                reason="joint limit")
    return q
