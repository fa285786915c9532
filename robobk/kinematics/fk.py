"""Forward kinematics and the position Jacobian, from the DH matrices.

The closed form below is derived from the product A₁A₂A₃A₄ of standard DH
link transforms ``Rz(θ)·Tz(d)·Tx(a)·Rx(α)`` with α = (π/2, 0, 0, 0).  The
seed's printed closed form is not that product (it puts d₄ where a₄ belongs,
drops the lateral offset d₂+d₃+d₄ and sets a_z = 1); this one is, and the
tests check it against :func:`forward_product` to 1e-9.

With c₁ = cos θ₁, θ₂₃ = θ₂+θ₃, θ₂₃₄ = θ₂+θ₃+θ₄, D = d₂+d₃+d₄::

    r  = a₂ cos θ₂ + a₃ cos θ₂₃ + a₄ cos θ₂₃₄       (reach in the arm plane)
    h  = a₂ sin θ₂ + a₃ sin θ₂₃ + a₄ sin θ₂₃₄       (height above the shoulder)
    p  = (c₁ r + s₁ D,  s₁ r − c₁ D,  d₁ + h)
    x₄ = (c₁ c₂₃₄, s₁ c₂₃₄, s₂₃₄)   y₄ = (−c₁ s₂₃₄, −s₁ s₂₃₄, c₂₃₄)   z₄ = (s₁, −c₁, 0)

All functions take joint angles of shape (..., 4) and broadcast.
"""

from __future__ import annotations

import numpy as np

from .arm import Arm, default_arm

__all__ = ["dh_matrix", "forward", "forward_product", "spoon_position", "spoon_pitch",
           "jacobian"]


def _arm(arm):
    return default_arm() if arm is None else arm


def dh_matrix(theta, d, a, alpha):
    """Standard DH link transform ``Rz(θ) Tz(d) Tx(a) Rx(α)`` (broadcasts over θ)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st * ca
    T[..., 0, 2] = st * sa
    T[..., 0, 3] = a * ct
    T[..., 1, 0] = st
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -ct * sa
    T[..., 1, 3] = a * st
    T[..., 2, 1] = sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = d
    T[..., 3, 3] = 1.0
    return T


def forward_product(q, arm: Arm | None = None):
    """⁰T₄ as the literal product of the four DH matrices (reference)."""
    arm = _arm(arm)
    q = np.asarray(q, dtype=float)
    T = dh_matrix(q[..., 0], arm.d[0], arm.a[0], arm.alpha[0])
    for i in range(1, 4):
        T = T @ dh_matrix(q[..., i], arm.d[i], arm.a[i], arm.alpha[i])
    return T


def _planar(q, arm):
    q = np.asarray(q, dtype=float)
    t2 = q[..., 1]
    t23 = t2 + q[..., 2]
    t234 = t23 + q[..., 3]
    a2, a3, a4 = arm.a[1], arm.a[2], arm.a[3]
    c2, c23, c234 = np.cos(t2), np.cos(t23), np.cos(t234)
    s2, s23, s234 = np.sin(t2), np.sin(t23), np.sin(t234)
    r = a2 * c2 + a3 * c23 + a4 * c234
    h = a2 * s2 + a3 * s23 + a4 * s234
    return q, (c2, c23, c234, s2, s23, s234), r, h


def forward(q, arm: Arm | None = None):
    """Pose ⁰T₄ of the spoon frame in the base frame, shape (..., 4, 4).

    Parameters
    ----------
    q : array_like (..., 4)
        DH joint angles (rad).

    Examples
    --------
    >>> import numpy as np
    >>> T = forward(np.zeros(4))
    >>> np.round(T[:3, 3], 4).tolist()
    [0.327, -0.0003, 0.1555]
    """
    arm = _arm(arm)
    q, (_, _, c234, _, _, s234), r, h = _planar(q, arm)
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    D = arm.d[1] + arm.d[2] + arm.d[3]
    T = np.zeros(q.shape[:-1] + (4, 4))
    T[..., 0, 0] = c1 * c234
    T[..., 1, 0] = s1 * c234
    T[..., 2, 0] = s234
    T[..., 0, 1] = -c1 * s234
    T[..., 1, 1] = -s1 * s234
    T[..., 2, 1] = c234
    T[..., 0, 2] = s1
    T[..., 1, 2] = -c1
    T[..., 0, 3] = c1 * r + s1 * D
    T[..., 1, 3] = s1 * r - c1 * D
    T[..., 2, 3] = arm.d[0] + h
    T[..., 3, 3] = 1.0
    return T


def spoon_position(q, arm: Arm | None = None):
    """Position (..., 3) of the spoon (end of the DH chain), metres.

    Cheaper than :func:`forward` when only the position is wanted.
    """
    arm = _arm(arm)
    q, _, r, h = _planar(q, arm)
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    D = arm.d[1] + arm.d[2] + arm.d[3]
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 0] = c1 * r + s1 * D
    out[..., 1] = s1 * r - c1 * D
    out[..., 2] = arm.d[0] + h
    return out


def spoon_pitch(q):
    """Spoon pitch θ₂+θ₃+θ₄ (rad) above the horizontal, wrapped into (−π, π]; 0 is level.

    The sum of three joint angles within their limits spans more than a turn:
    a level spoon can read 2π unwrapped.
    """
    q = np.asarray(q, dtype=float)
    s = q[..., 1] + q[..., 2] + q[..., 3]
    return np.pi - np.mod(np.pi - s, 2 * np.pi)


def jacobian(q, arm: Arm | None = None):
    """Analytic 3×4 position Jacobian ∂p/∂q, shape (..., 3, 4).

    Column 1 is ẑ₀ × p = (−p_y, p_x, 0); columns 2–4 lie in the arm plane.
    """
    arm = _arm(arm)
    q, (c2, c23, c234, s2, s23, s234), r, h = _planar(q, arm)
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    D = arm.d[1] + arm.d[2] + arm.d[3]
    a2, a3, a4 = arm.a[1], arm.a[2], arm.a[3]
    J = np.zeros(q.shape[:-1] + (3, 4))
    J[..., 0, 0] = -(s1 * r - c1 * D)
    J[..., 1, 0] = c1 * r + s1 * D
    dr = (-h, -(a3 * s23 + a4 * s234), -a4 * s234)
    dz = (r, a3 * c23 + a4 * c234, a4 * c234)
    for k in range(3):
        J[..., 0, k + 1] = c1 * dr[k]
        J[..., 1, k + 1] = s1 * dr[k]
        J[..., 2, k + 1] = dz[k]
    return J
