"""The HTML summary of a simulated meal: numbers and three plots (matplotlib, embedded PNG).

Plots: the joint angles over time; the spoon's speed against its distance to
the mouth (with P12's limits drawn); the state timeline of the net.
"""

from __future__ import annotations

import base64
import json

import numpy as np

from ..htmlreport import png_base64, render

__all__ = ["write_html", "figures"]


def figures(result) -> dict[str, str]:
    """The three plots as base64 PNGs, by name.  A plant without a trace and a safety monitor
    (``robobk run`` without its twin) gives the timeline only."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trace = getattr(result.plant, "trace", None)
    monitor = getattr(result.plant, "monitor", None)
    out = {}
    if trace is not None and monitor is not None:
        out.update(_motion_figures(plt, np.array(trace) if trace else np.zeros((0, 7)), monitor))
    out["timeline"] = _timeline_figure(plt, result)
    return out


def _motion_figures(plt, tr, monitor) -> dict[str, str]:
    out = {}
    fig, ax = plt.subplots(figsize=(8, 3.2))
    for j in range(4):
        if len(tr):
            ax.plot(tr[:, 0], np.degrees(tr[:, 1 + j]), label=f"J{j + 1}")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("DH joint angle (deg)")
    if len(tr):
        ax.legend(loc="upper right", ncol=4, fontsize=8)
    ax.grid(alpha=0.3)
    out["joints"] = png_base64(fig)
    fig, ax = plt.subplots(figsize=(8, 3.2))
    lim = monitor.limits
    if len(tr):
        ax.scatter(tr[:, 6], tr[:, 5], s=3, alpha=0.5)
    ax.axvline(lim.near_face_m, color="k", lw=0.8, ls="--", label=f"{lim.near_face_m} m")
    ax.axvline(lim.keepout_m, color="r", lw=0.8, label=f"keep-out {lim.keepout_m} m")
    ax.hlines(lim.max_speed_near_face_mps, 0, lim.near_face_m, color="r", lw=1.2,
              label=f"P12 {lim.max_speed_near_face_mps} m/s")
    ax.set_xlabel("spoon bowl's nearest point: distance to the mouth (m)")
    ax.set_ylabel("spoon speed (m/s)")
    ax.set_xscale("log")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    out["speed"] = png_base64(fig)
    return out


def _timeline_figure(plt, result) -> str:
    fig, ax = plt.subplots(figsize=(8, 2.8))
    places = list(result.supervisor.net.place_names)
    tl = result.timeline + [(result.supervisor.now(), result.timeline[-1][1])]
    ts = [t for t, _ in tl]
    ys = [places.index(p) if p in places else -1 for _, p in tl]
    ax.step(ts, ys, where="post")
    ax.set_yticks(range(len(places)))
    ax.set_yticklabels(places, fontsize=7)
    ax.set_xlabel("simulated time (s)")
    ax.set_title("state of the net", fontsize=9)
    ax.grid(alpha=0.3)
    return png_base64(fig)


def camera_frames(result) -> list[tuple[str, str]]:
    """A few annotated camera frames the meal's detectors worked on (face box, mouth, food),
    as base64 PNGs with their labels."""
    import cv2

    snaps = getattr(getattr(result.meal, "perception", None), "snapshots", None) or []
    out = []
    for label, t, bgr in snaps:
        ok, buf = cv2.imencode(".png", bgr)
        if ok:
            out.append((f"{label} at t = {t:.1f} s", base64.b64encode(buf.tobytes()).decode()))
    return out


def write_html(path, result, summary: dict, heading: str = "Simulated meal") -> None:
    """Write the report to ``path`` (``heading``: "Simulated meal", or "Meal on PORT" for
    ``robobk run``)."""
    verdict = summary.get("safety_verdict", "?")
    doc = render("robobk", "meal.html.j2", title=f"RoboBK: {heading.lower()}", heading=heading,
                 verdict=verdict, trail=summary.get("trail", []), figures=figures(result),
                 camera=camera_frames(result),
                 rows=[(k, json.dumps(v)) for k, v in summary.items() if k != "trail"])
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc)

