"""The HTML summary of a meal (``robobk simulate``, ``robobk run``): the verdict, the bites,
the time in each state, the faults (:mod:`robobk.sim.meal_page`), and three plots
(matplotlib, embedded PNG).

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


#: the figures at the top of the page: (summary key, label)
KEY_FIGURES = [("bites_delivered", "bites delivered"), ("bites_requested", "bites requested"),
               ("final_place", "final place"), ("plant_time_s", "plant time (s)"),
               ("sim_time_s", "simulated time (s)"), ("wall_time_s", "wall time (s)"),
               ("safety_verdict", "safety verdict"),
               ("peak_speed_near_face_mps", "peak spoon speed near the face (m/s)"),
               ("min_mouth_distance_m", "closest spoon-to-mouth distance (m)")]


def _detail(v) -> str:
    if isinstance(v, dict):
        return ", ".join(f"{k} {_detail(x)}" for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_detail(x) for x in v) + "]"
    return "–" if v is None else str(v)


def write_html(path, result, summary: dict, heading: str = "Simulated meal") -> None:
    """Write the report to ``path`` (``heading``: "Simulated meal", or "Meal on PORT" for
    ``robobk run``): the verdict and why, the key figures, the bites, the time in each
    state, the faults, the plots, the camera's frames, the links to the log and
    summary.json, and every other figure of the summary."""
    from .meal_page import meal_facts

    verdict = summary.get("safety_verdict", "?")
    facts = meal_facts(summary, result.timeline, result.supervisor.now())
    shown = {k for k, _ in KEY_FIGURES} | {"trail", "why", "ok", "log", "html", "violations"}
    doc = render("robobk", "meal.html.j2", title=f"RoboBK: {heading.lower()}", heading=heading,
                 verdict=verdict, ok=summary.get("ok"), why=summary.get("why", ""),
                 trail=summary.get("trail", []), figures=figures(result),
                 camera=camera_frames(result), facts=facts,
                 key_figures=[(label, summary[k]) for k, label in KEY_FIGURES if k in summary],
                 rows=[(k, _detail(v)) for k, v in summary.items() if k not in shown])
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc)
