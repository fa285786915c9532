"""Benchmarks of the panel's camera view (for ``make bench``): frames per second to the page.

:func:`bench_camera` serves the panel in this process (uvicorn in a thread, as ``robobk
serve``: the connection gate on) and reads ``GET /api/camera.mjpg`` as the page's
``<img>`` does, counting the JPEG parts that arrive and the gaps between them:

* ``drake_idle``: the simulated arm (Drake, its camera rendered at the panel's rate) at
  real time, parked: every frame is a render;
* ``drake_meal``: the same during a one-bite meal started from the API (the actions'
  vision runs on the frames it looks at, in the same loop);
* ``video_source``: the ideal plant with a 30 frames/s video of a face as the page's camera
  (``--camera``): the page's own face detector runs on every frame it shows;
* ``stop_with_streams``: with three camera streams open, how long ``POST /api/events``
  ``u8`` (Stop) takes to be answered (the Stop path is not starved).

Run ``python -m benchmarks.camera [--quick]``; it prints one JSON object.
"""

from __future__ import annotations

import json
import os
import socket
import statistics
import sys
import tempfile
import threading
import time

__all__ = ["bench_camera", "TARGETS"]

TARGETS = {"fps": 10.0}
CLIENT = {"X-Robobk-Client": "benchmark-client-0123456789abcdef"}


def _serve(asm, time_scale=1.0):
    import uvicorn

    from robobk.panel.app import create_app
    from robobk.panel.config import load_panel_config
    from robobk.panel.gate import Gate, gated_h11
    from robobk.panel.session import PanelSession

    session = PanelSession(asm, time_scale=time_scale)
    gate = Gate(load_panel_config().connections)
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(64)
    server = uvicorn.Server(uvicorn.Config(create_app(session, gate=gate), log_level="warning",
                                           ws="websockets-sansio", lifespan="on",
                                           http=gated_h11(gate), timeout_graceful_shutdown=2))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    session.start()
    thread.start()
    while not server.started:
        time.sleep(0.01)

    def stop():
        server.should_exit = True
        thread.join(10)
        session.shutdown("benchmark over")
        sock.close()

    return f"http://127.0.0.1:{sock.getsockname()[1]}", session, stop


def _read_stream(url, seconds, until=None):
    """Parts of the camera stream received over ``seconds`` (or until ``until()``)."""
    import httpx

    stamps, cpu0 = [], time.process_time()
    with httpx.stream("GET", url + "/api/camera.mjpg", timeout=10) as r:
        assert r.status_code == 200, r.status_code
        t0 = None
        for chunk in r.iter_bytes():
            now = time.monotonic()
            for _ in range(chunk.count(b"--robobk-frame")):
                stamps.append(now)
            if t0 is None and stamps:
                t0 = stamps[0]
            if t0 is not None and (now - t0 > seconds or (until is not None and until())):
                break
    out = _fps(stamps[1:])          # the first part waits for the connection
    # the process's CPU (server, meal loop, renderer, this reader) per frame: what the view
    # costs whatever else the machine runs
    out["cpu_ms_per_frame"] = round(1000 * (time.process_time() - cpu0) / max(1, len(stamps)), 1)
    return out


def _fps(stamps):
    if len(stamps) < 3:
        return {"frames": len(stamps), "fps": 0.0}
    gaps = [1000 * (b - a) for a, b in zip(stamps, stamps[1:])]
    q = statistics.quantiles(gaps, n=10)
    return {"frames": len(stamps), "seconds": round(stamps[-1] - stamps[0], 2),
            "fps": round((len(stamps) - 1) / (stamps[-1] - stamps[0]), 2),
            "gap_median_ms": round(statistics.median(gaps), 1),
            "gap_p10_ms": round(q[0], 1), "gap_p90_ms": round(q[-1], 1),
            "gap_max_ms": round(max(gaps), 1)}


def _video(path, seconds=20, fps=30):
    import cv2
    import numpy as np
    from skimage import data

    face = cv2.cvtColor(cv2.resize(data.astronaut(), (360, 360)), cv2.COLOR_RGB2BGR)
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (640, 480))
    for i in range(seconds * fps):
        img = np.full((480, 640, 3), 180, np.uint8)
        x = 100 + int(80 * np.sin(i / 20))            # the face moves a little
        img[60:420, x:x + 360] = face
        out.write(img)
    out.release()


def _stops(url, n):
    import httpx

    streams, stop_ms = [], []
    try:
        for _ in range(3):
            c = httpx.Client(timeout=10)
            r = c.send(c.build_request("GET", url + "/api/camera.mjpg"), stream=True)
            assert r.status_code == 200
            streams.append((c, r))
        time.sleep(1.0)
        with httpx.Client(timeout=10) as c:
            for _ in range(n):
                t = time.perf_counter()
                r = c.post(url + "/api/events", json={"signal": "u8"}, headers=CLIENT)
                stop_ms.append(1000 * (time.perf_counter() - t))
                assert r.status_code in (200, 409), r.text
                time.sleep(0.2)
    finally:
        for c, r in streams:
            r.close()
            c.close()
    return {"n": n, "median_ms": round(statistics.median(stop_ms), 1),
            "max_ms": round(max(stop_ms), 1), "streams_open": len(streams)}


def _render_ms(n):
    """The Drake camera's render of one frame (what bounds the simulated arm's view)."""
    from robobk.panel.assembly import assemble
    from robobk.panel.camera import FPS

    plant = assemble(plant="drake", bites=1).plant
    ts = []
    for _ in range(n):
        plant.advance(1.0 / FPS)
        t = time.perf_counter()
        plant.camera_frame()
        ts.append(1000 * (time.perf_counter() - t))
    q = statistics.quantiles(ts, n=10)
    return {"n": n, "median_ms": round(statistics.median(ts), 1), "p10_ms": round(q[0], 1),
            "p90_ms": round(q[-1], 1)}


def bench_camera(quick: bool = False) -> dict:
    """Frames per second to the page (see the module notes); ``quick``: shorter reads."""
    import httpx

    from robobk.panel.assembly import assemble
    from robobk.vision.sources import open_source

    secs = 5 if quick else 15
    out = {"render": _render_ms(10 if quick else 30)}
    url, session, stop = _serve(assemble(plant="drake", bites=1))
    try:
        out["drake_idle"] = _read_stream(url, secs)
        r = httpx.post(url + "/api/events", json={"signal": "u1"}, headers=CLIENT, timeout=10)
        assert r.status_code == 200, r.text
        out["drake_meal"] = _read_stream(url, 2 * secs, until=lambda: session.state()["place"] == "X0")
        out["drake_meal"]["places"] = session.state()["place"]
        out["stop_with_streams"] = _stops(url, 3 if quick else 8)
    finally:
        stop()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "face.avi")
        _video(path, seconds=10 if quick else 30)
        url, session, stop = _serve(assemble(plant="ideal", bites=1, camera_source=open_source(path)))
        try:
            out["video_source"] = _read_stream(url, secs)
        finally:
            stop()
    out["targets"] = TARGETS
    out["pass"] = {k: out[k]["fps"] >= TARGETS["fps"] for k in ("drake_idle", "drake_meal", "video_source")}
    return out


def to_markdown(r: dict) -> str:
    rows = ["| view | frames/s | gap median (p10–p90, max) | frames | CPU per frame | target |",
            "|---|---|---|---|---|---|"]
    names = {"drake_idle": "simulated arm, parked (Drake render each frame)",
             "drake_meal": "simulated arm, during a 1-bite meal",
             "video_source": "ideal plant + 30 frames/s video (`--camera`), page's own detector"}
    for k, name in names.items():
        x = r[k]
        ok = "meets" if r["pass"][k] else "**misses**"
        rows.append(f"| {name} | {x['fps']} | {x.get('gap_median_ms')} ms ({x.get('gap_p10_ms')}–"
                    f"{x.get('gap_p90_ms')}, {x.get('gap_max_ms')}) | {x['frames']} | "
                    f"{x.get('cpu_ms_per_frame')} ms | "
                    f"≥ {TARGETS['fps']:g} ({ok}) |")
    d = r["render"]
    rows += ["", f"One Drake render of the arm camera (640 × 480): median {d['median_ms']} ms "
             f"(p10–p90 {d['p10_ms']}–{d['p90_ms']}, n {d['n']}), in the same run."]
    s = r["stop_with_streams"]
    rows += ["", f"Stop (`POST /api/events` u8) with {s['streams_open']} camera streams open: "
             f"median {s['median_ms']} ms, max {s['max_ms']} ms over {s['n']}.",
             "", "Frames counted as they arrive at an HTTP client reading `GET /api/camera.mjpg` "
             "(as the page's `<img>` does), server in the same process, real time (time scale 1); "
             "the panel takes at most 15 frames/s."]
    return "\n".join(rows)


if __name__ == "__main__":
    print(json.dumps(bench_camera(quick="--quick" in sys.argv), indent=2))
