"""The camera view as a stream: ``GET /api/camera.mjpg`` (multipart JPEG, one part a frame).

The page's ``<img>`` shows the stream as it comes (every browser plays
``multipart/x-mixed-replace``): a new frame is sent as soon as the panel has taken one
(:meth:`~robobk.panel.session.PanelSession.camera_view`, at most
:data:`~robobk.panel.camera.FPS` a second), each drawn with its own frame's detections
(:func:`~robobk.panel.camera.overlay`): the actions' detections when their vision looked
at that frame, else the panel's own look at it (:func:`~robobk.panel.camera.own_look`,
judged by the actions' target rule).  A frame is encoded once, whoever watches
(:class:`CameraFeed`).

The stream is one of the server's bounded connections (:mod:`robobk.panel.gate`): it is
refused (503, ``Retry-After``) when websockets and streams hold half the bound, and, being
plain HTTP, it is closed before a Stop would be refused.  The pairing rules are the
guard's, as for every path.  ``GET /api/camera.jpg`` is one frame.
"""

from __future__ import annotations

import asyncio
import threading

from starlette.concurrency import run_in_threadpool
from starlette.responses import JSONResponse, Response, StreamingResponse

from .camera import FPS, frame_jpeg, own_look

__all__ = ["CameraFeed", "camera_routes", "BOUNDARY"]

BOUNDARY = "robobk-frame"
LOOK_WAIT_S = 0.03      # how long a frame waits for the panel's own look at it


class CameraFeed:
    """The latest frame as JPEG, encoded once per frame (thread-safe)."""

    def __init__(self, session, quality: int = 80):
        self.session = session
        self.quality = quality
        self._lock = threading.Lock()
        self._last = (None, None)             # (the view encoded, its JPEG)
        self.encoded = 0
        self.last_detections = None           # what the last frame encoded was drawn with
        self._pool = None                     # the panel's own look, one frame at a time
        self._look = None
        self._look_seq = None

    def jpeg(self) -> tuple[int, bytes]:
        """``(frame number, JPEG)`` of the latest frame."""
        with self._lock:
            view = self.session.camera_view()
            seq, frame, det, q = view
            last, jpeg = self._last
            if last is not None and all(a is b for a, b in zip(last, view)):
                return seq, jpeg
            if det is None and frame is not None:   # the actions did not look: the panel does
                det = self._own_look(seq, frame, q)
            jpeg = frame_jpeg(frame, seq, det, self.quality)
            self._last = (view, jpeg)
            self.last_detections = det
            self.encoded += 1
            return seq, jpeg


    def _own_look(self, seq, frame, q):
        """The panel's own detections of frame ``seq`` if they are ready within
        ``LOOK_WAIT_S`` (a face followed takes a few ms; a search of a frame without a face
        longer): the look runs in its own thread and never holds the stream back — a frame
        whose look is not done is sent without detections (and says so)."""
        import concurrent.futures as cf

        if self._look is None or (self._look.done() and self._look_seq != seq):
            if self._pool is None:
                self._pool = cf.ThreadPoolExecutor(1, thread_name_prefix="panel-look")
            self._look_seq = seq
            self._look = self._pool.submit(self._look_at, seq, frame, q)
        if self._look_seq != seq:
            return None                         # still looking at an older frame
        try:
            return self._look.result(timeout=LOOK_WAIT_S)
        except cf.TimeoutError:
            return None

    def _look_at(self, seq, frame, q):
        from ..feeding.mouth import _LOCK, vision

        v = vision()                            # takes _LOCK itself: outside it
        with _LOCK:
            return own_look(v, frame, seq, q, self.session.camera_perception())


def _part(jpeg: bytes) -> bytes:
    return (f"--{BOUNDARY}\r\nContent-Type: image/jpeg\r\nContent-Length: {len(jpeg)}\r\n\r\n"
            .encode("ascii") + jpeg + b"\r\n")


def camera_routes(session, gate=None):
    """The two camera endpoints (Starlette handlers): one frame, and the stream."""
    feed = CameraFeed(session)

    async def camera(request):
        _, jpeg = await run_in_threadpool(feed.jpeg)
        return Response(jpeg, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    async def stream(request):
        if gate is not None and not gate.stream_ok():
            return JSONResponse({"error": "expected room for a camera stream, found the server's "
                                          "long-lived connections at their bound: try again"},
                                503, headers={"Retry-After": "2"})
        async def frames():
            if gate is not None:
                gate.streams += 1
            try:
                sent, period = None, 1.0 / FPS
                while not session.stopped:
                    seq, _ = session.camera_view()[:2]
                    if seq != sent or sent is None:
                        sent, jpeg = await run_in_threadpool(feed.jpeg)
                        yield _part(jpeg)
                    await asyncio.sleep(period / 3)
            finally:
                if gate is not None:
                    gate.streams -= 1

        return StreamingResponse(frames(), media_type=f"multipart/x-mixed-replace; boundary={BOUNDARY}",
                                 headers={"Cache-Control": "no-store"})

    return camera, stream, feed
