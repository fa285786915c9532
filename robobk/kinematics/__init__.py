"""Kinematics of the RoboBK arm: DH forward kinematics, analytic IK, Jacobian.

All angles are DH joint angles in radians (``q`` of shape (..., 4)); all
positions are metres in the DH base frame, which is also the scene's world
frame (x towards the person, z up).  The URDF's joint angles differ by a sign
and offset per joint, given as data in ``models/arm.yaml`` (see
:meth:`Arm.to_urdf`).

Examples
--------
>>> import numpy as np
>>> q = inverse([0.22, 0.05, 0.18], pitch=0.0, elbow="up")
>>> np.allclose(spoon_position(q), [0.22, 0.05, 0.18])
True
"""

from .arm import ARM_FILE, MODELS_DIR, Arm, ArmFile, default_arm, load_arm
from .fk import dh_matrix, forward, forward_product, jacobian, spoon_pitch, spoon_position
from .ik import inverse, inverse_many, wrap
from .workspace import reachable, sample_joints, workspace

__all__ = [
    "ARM_FILE", "MODELS_DIR", "Arm", "ArmFile", "default_arm", "load_arm",
    "dh_matrix", "forward", "forward_product", "jacobian", "spoon_pitch", "spoon_position",
    "inverse", "inverse_many", "wrap",
    "reachable", "sample_joints", "workspace",
]
