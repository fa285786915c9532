"""Workspace sampling (the seed's Monte-Carlo method, vectorised)."""

from __future__ import annotations

import numpy as np

from .arm import Arm, default_arm
from .fk import spoon_position

__all__ = ["sample_joints", "workspace", "reachable"]


def sample_joints(n: int, rng=None, arm: Arm | None = None):
    """``n`` joint vectors (n, 4) drawn uniformly inside the joint limits."""
    arm = default_arm() if arm is None else arm
    rng = np.random.default_rng(rng)
    return arm.lower + (arm.upper - arm.lower) * rng.random((n, 4))


def workspace(n: int = 2000, rng=0, arm: Arm | None = None):
    """Monte-Carlo workspace: ``(q, p)`` for ``n`` random joint vectors.

    The seed used 2000 points; pass more for a denser cloud (FK runs at
    millions of configurations per second).
    """
    q = sample_joints(n, rng, arm)
    return q, spoon_position(q, arm)


def reachable(positions, pitch=0.0, arm: Arm | None = None):
    """Boolean (N,): some elbow branch reaches each position within limits."""
    from .ik import inverse_many

    _, up = inverse_many(positions, pitch, "up", arm)
    _, down = inverse_many(positions, pitch, "down", arm)
    return up | down
