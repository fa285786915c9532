"""Plants: the robot as the supervisor sees it.

:class:`Plant` is the protocol (see :mod:`robobk.plants.base`);
``DrakePlant`` (:mod:`robobk.plants.drake`) simulates it with Drake and
``SerialPlant`` (:mod:`robobk.plants.serial`) drives the firmware.  Concrete
plants are imported from their modules so that importing this package stays
cheap (Drake is loaded only when a simulated plant is built).
"""

from .base import EVENT_NAMES, CameraFrame, JointState, Plant, PlantEvent

__all__ = ["Plant", "PlantEvent", "JointState", "CameraFrame", "EVENT_NAMES"]
