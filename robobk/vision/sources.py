"""Camera sources behind one interface, and a watchdog for a stale or frozen stream.

A source yields :class:`~robobk.plants.CameraFrame` objects (``time``,
``image`` as H × W × 3 RGB uint8, ``truth``: empty except for the simulator
and for recordings that carry it) through ``read()`` (``None`` at the end of
a recording or when no new frame is there) and is closed with ``close()``.

=============================  ==========================================================
:class:`OpenCVSource`          ``cv2.VideoCapture`` on a camera index (``0``), a device
                               (``/dev/video0``), a URL (``rtsp://…``) or a video file; a
                               video's frames are timed by its frame rate
:class:`FolderSource`          the images of a folder in name order (a recording);
                               ``truth.jsonl`` beside them, one object per image, is
                               read as the recording's truth
:class:`PlantSource`           a plant's camera (``plant.camera_frame()``: the Drake
                               plant's ``RgbdSensor`` render, timed by the plant clock)
=============================  ==========================================================

:func:`open_source` picks one from a string as the command line gives it;
:class:`ExternalCamera` puts a source in place of a plant's own camera.
:class:`StreamWatch` says when frames stop coming (``stale``: the timestamp
has not advanced) or stop changing (``frozen``: the pixels are identical) for
longer than its limit; the plants raise that as the fault ``camera_lost``.

Examples
--------
>>> import numpy as np
>>> from robobk.plants import CameraFrame
>>> w = StreamWatch(stale_s=0.5)
>>> w.check(CameraFrame(0.0, np.zeros((4, 4, 3), np.uint8)), now=0.0) is None
True
>>> w.check(CameraFrame(0.0, np.zeros((4, 4, 3), np.uint8)), now=0.6)
'stale'
"""

from __future__ import annotations

import json
import zlib
from pathlib import Path

import numpy as np

from ..errors import RobobkError
from ..plants.base import CameraFrame

__all__ = ["CameraError", "OpenCVSource", "FolderSource", "PlantSource", "open_source",
           "StreamWatch", "ExternalCamera", "IMAGE_SUFFIXES"]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm")
VIDEO_SUFFIXES = (".mp4", ".avi", ".mkv", ".mov", ".webm", ".mjpg", ".mjpeg")


class CameraError(RobobkError):
    """A camera source cannot be opened or read."""


class OpenCVSource:
    """``cv2.VideoCapture`` on an index, a device path, a URL or a video file."""

    def __init__(self, spec, clock=None):
        import time

        import cv2

        self._cv2 = cv2
        self.spec = spec
        self._clock = clock or time.monotonic
        try:                                 # one message of ours, not OpenCV's warnings too
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
        except AttributeError:               # pragma: no cover - older OpenCV
            pass
        target = int(spec) if isinstance(spec, int) or str(spec).isdigit() else str(spec)
        self.is_file = isinstance(target, str) and Path(target).suffix.lower() in VIDEO_SUFFIXES
        if self.is_file and not Path(target).is_file():
            raise CameraError(f"camera {spec!r}: no such video file")
        self._cap = cv2.VideoCapture(target)
        if not self._cap.isOpened():
            raise CameraError(f"camera {spec!r}: cannot be opened (expected a camera index, a "
                              f"device such as /dev/video0, a URL or a video file)")
        self.fps = float(self._cap.get(cv2.CAP_PROP_FPS) or 0.0) or 30.0
        self._n = 0
        self._t0 = self._clock()
        truth = Path(str(target) + ".truth.jsonl") if self.is_file else None
        self.truth = _read_truth(truth) if truth is not None and truth.is_file() else []

    def read(self) -> CameraFrame | None:
        ok, bgr = self._cap.read()
        if not ok or bgr is None:
            return None
        t = self._n / self.fps if self.is_file else self._clock() - self._t0
        truth = self.truth[self._n] if self._n < len(self.truth) else {}
        self._n += 1
        return CameraFrame(float(t), self._cv2.cvtColor(bgr, self._cv2.COLOR_BGR2RGB), truth)

    def close(self) -> None:
        self._cap.release()


def _read_truth(path):
    out = []
    for i, line in enumerate(Path(path).read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError as exc:
            raise CameraError(f"{path}:{i}: expected one JSON object a line, found: {exc.msg}") from None
    return out


class FolderSource:
    """The images of a folder in name order, ``fps`` apart (``truth.jsonl`` optional)."""

    def __init__(self, folder, fps: float = 10.0):
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise CameraError(f"camera {str(folder)!r}: not a folder of images")
        self.files = sorted(p for p in self.folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        if not self.files:
            raise CameraError(f"camera {str(folder)!r}: the folder holds no images "
                              f"(expected files ending {', '.join(IMAGE_SUFFIXES)})")
        self.fps = float(fps)
        t = self.folder / "truth.jsonl"
        self.truth = _read_truth(t) if t.is_file() else []
        self._n = 0

    def read(self) -> CameraFrame | None:
        import cv2

        while self._n < len(self.files):
            i = self._n
            self._n += 1
            from ..errors import RobobkError
            from .imageio import read_image
            try:
                bgr = read_image(self.files[i], cv2.IMREAD_COLOR)
            except RobobkError as exc:
                raise CameraError(str(exc)) from None
            truth = self.truth[i] if i < len(self.truth) else {}
            return CameraFrame(i / self.fps, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), truth)
        return None

    def close(self) -> None:
        pass


class PlantSource:
    """A plant's own camera (``plant.camera_frame()``); ``None`` until a new frame is there."""

    def __init__(self, plant):
        self.plant = plant
        self._last = None

    def read(self) -> CameraFrame | None:
        f = self.plant.camera_frame()
        if f is None or f is self._last:
            return None
        self._last = f
        return f

    def close(self) -> None:
        pass


def open_source(spec, fps: float = 10.0):
    """A source from a command-line string: an index, a device, a URL, a video or a folder."""
    s = str(spec)
    if Path(s).is_dir():
        return FolderSource(s, fps)
    if Path(s).suffix.lower() in IMAGE_SUFFIXES:
        raise CameraError(f"camera {s!r}: a single image is not a stream (use a folder of "
                          f"images, or `robobk vision detect IMAGE`)")
    return OpenCVSource(s)


class StreamWatch:
    """Flag a stream whose timestamps (``stale``) or pixels (``frozen``) stop advancing.

    ``check(frame, now)`` returns ``None`` while the stream is alive, else
    the reason, once the condition has lasted longer than ``stale_s`` of the
    caller's clock (``now``: the plant's time).  A frozen image is detected
    by a CRC of a sparse sample of its pixels; a simulator whose scene is
    still renders identical frames, so the plant arms the frozen check only
    for real cameras (``frozen=True``).
    """

    def __init__(self, stale_s: float = 1.0, frozen: bool = True):
        self.stale_s = float(stale_s)
        self.frozen = bool(frozen)
        self._t = None          # last frame time seen
        self._t_since = None    # when (caller clock) that frame time was first seen
        self._crc = None
        self._crc_since = None

    def check(self, frame, now: float) -> str | None:
        if frame is None:
            if self._t_since is None:
                self._t_since = now
            return "stale" if now - self._t_since > self.stale_s else None
        if self._t is None or frame.time > self._t:
            self._t, self._t_since = frame.time, now
        elif now - self._t_since > self.stale_s:
            return "stale"
        if self.frozen and frame.image is not None:
            img = np.asarray(frame.image)
            crc = zlib.crc32(np.ascontiguousarray(img[::7, ::5]).tobytes())
            if crc != self._crc:
                self._crc, self._crc_since = crc, now
            elif now - self._crc_since > self.stale_s:
                return "frozen"
        return None


class ExternalCamera:
    """A plant whose camera is ``source`` (a real camera, a recording) instead of its own.

    Everything but :meth:`camera_frame` and :meth:`events` is the wrapped
    plant's.  Each :meth:`camera_frame` call reads the source's next frame,
    restamped with the plant's clock; when the stream goes stale or frozen
    (:class:`StreamWatch`, ``stale_s``) the plant's events gain one
    ``camera_lost`` fault (the supervisor maps it to u8).
    """

    def __init__(self, plant, source, stale_s: float = 1.0, frozen: bool = True):
        self.__dict__.update(plant=plant, source=source, watch=StreamWatch(stale_s, frozen),
                             _frame=None, _lost=False, _pending=[])

    def __getattr__(self, name):
        return getattr(self.__dict__["plant"], name)

    def camera_frame(self):
        now = self.plant.now()
        f = self.source.read()
        if f is not None:
            self._frame = CameraFrame(now, f.image, f.truth)
        why = self.watch.check(f if f is None else self._frame, now)
        if why is not None and not self._lost:
            from ..plants.base import PlantEvent
            self._lost = True
            self._pending.append(PlantEvent("camera_lost", now, {"reason": why,
                                                                  "camera": str(getattr(self.source, "spec", ""))}))
        return self._frame

    def events(self):
        out = list(self.plant.events()) + self._pending
        self._pending.clear()
        return out

    def close(self):
        self.source.close()
        self.plant.close()
