"""The calibration's and the capture's limits, as plain data: the command line reads them to
build its options without importing NumPy or OpenCV (``robobk --help`` stays light).

:data:`HANDEYE_LIMITS` (``robobk.vision.calibration``): the least turn between views and
the least angle between their axes, the farthest the camera may sit from the forearm, and
the board's allowed spread over the views (default and range).  :data:`CAPTURE_LIMITS`
(``robobk.vision.capture``): the number of views (range, default) and the joint offsets
of the planned poses.
"""

__all__ = ["HANDEYE_LIMITS", "CAPTURE_LIMITS"]

HANDEYE_LIMITS = {"min_turn_deg": 5.0, "min_axis_deg": 15.0, "max_mount_m": 0.3,
                  "spread_mm": 5.0, "spread_mm_range": (0.1, 50.0),
                  "spread_deg": 2.0, "spread_deg_range": (0.05, 20.0)}

CAPTURE_LIMITS = {"views": (3, 40), "default_views": 12, "j1_deg": 10.0, "j23_deg": 6.0}
