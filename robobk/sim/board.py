"""The calibration chessboard of docs/build.md ("Camera") on the simulated table.

``robobk calibrate capture --port sim`` takes its views on the Drake twin's rendered camera,
and the maker's board lies flat where the bowl goes: :class:`BoardOnTable` draws that board
into each rendered frame (the board's plane through the camera's pinhole, the homography
``K [r1 r2 t]`` of :func:`~robobk.vision.calibration.render_board`, then the lens of the
camera file), seen from the pose Drake rendered the frame from.  The board covers what is
under it (the docs take the bowl away first).  It is the simulator's picture of a real
object; the calibration that reads the views sees only pixels and the joints the arm
reported.

The board is the docs' ``--board 9x6 --square 0.025``: 9 × 6 inner corners of 25 mm, its
centre over the bowl's place, its rows along the table's x axis, printed with a white
border of 20 mm (the sheet around the squares: the corner finder needs it).
"""

from __future__ import annotations

import numpy as np

__all__ = ["BOARD", "SQUARE", "board_on_table", "BoardOnTable"]

#: inner corners (columns, rows) and the square's side (m): docs/build.md's board
BOARD = (9, 6)
SQUARE = 0.025
#: the printed sheet's white border around the squares, in squares (the corner finder needs it)
MARGIN = 0.8


def board_on_table(centre_xy, board=BOARD, square=SQUARE, z: float = 0.0005) -> np.ndarray:
    """``X_WB``: the board's frame (origin at its first inner corner, z out of the printed
    face) lying face up on the table top, centred on ``centre_xy``."""
    c, r = board
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1.0, -1.0])        # face up: the board's z points down into
    X[:3, 3] = (centre_xy[0] - (c - 1) * square / 2,   # the table, its y along the table's -y
                centre_xy[1] + (r - 1) * square / 2, z)
    return X


class BoardOnTable:
    """``grab()`` for a twin (:class:`~robobk.plants.drake.DrakePlant` with its camera on):
    its latest frame with the board drawn in."""

    def __init__(self, twin, board=BOARD, square=SQUARE, X_WB=None):
        self.twin, self.board, self.square = twin, board, square
        self.X_WB = board_on_table(twin.bowl_W[:2], board, square) if X_WB is None else X_WB

    def _X_WC(self) -> np.ndarray:
        t = self.twin
        X = t.plant.EvalBodyPoseInWorld(t.plant_context, t.cam_body).multiply(t.X_BC)
        return X.GetAsMatrix4()

    def __call__(self):
        from ..plants import CameraFrame
        from ..vision.calibration import render_board

        frame = self.twin.camera_frame()
        if frame is None or frame.image is None:
            return frame
        cam = self.twin.cam
        X_CB = np.linalg.inv(self._X_WC()) @ self.X_WB
        board, mask = render_board(cam, X_CB, self.board, self.square, with_mask=True,
                                   margin=MARGIN)   # the pinhole render, then the lens
        board, mask = cam.distort(board), cam.distort(mask)
        image = np.where(mask[:, :, None] > 0, board, np.asarray(frame.image)).astype(np.uint8)
        return CameraFrame(frame.time, image, frame.truth)
