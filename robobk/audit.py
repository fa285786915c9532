"""Audit a meal from its log alone: the trajectory the safety monitor judged, and P10–P13 again.

While a meal runs, :class:`TrajectoryRecorder` writes to the supervisor's log
every :class:`~robobk.safety.Sample` the safety monitor judged, at the
plant's step, with the place it judged it in:

``monitor``
    Once, first: the limits (``SafetyLimits``), the joint limits and motor
    capacities, and the names of the trajectory's columns.
``traj``
    Up to :data:`BATCH` samples: ``t0``/``t1`` (plant time), ``n``,
    ``places`` (run-length pairs ``[place, count]``) and ``data``: the
    samples as little-endian float64 rows of :data:`COLUMNS`, zlib-compressed,
    base64 (about 120 bytes a step: exact, so the audit recomputes the
    figures to the last digit).
``safety``
    Last, before ``end``: the monitor's own summary (violations, minimum
    mouth distance, peak speed near the face, peak torque ratio).

:func:`audit` rebuilds the samples from the log and runs a fresh
:class:`~robobk.safety.SafetyMonitor` over them: its verdicts and figures
must equal the ``safety`` record.  Nothing of the simulation is re-run.

Examples
--------
>>> import numpy as np
>>> from robobk.safety import SafetyLimits, SafetyMonitor, Sample
>>> from robobk.supervisor import MemoryLog
>>> log = MemoryLog()
>>> mon = SafetyMonitor(SafetyLimits(), -np.ones(4), np.ones(4), np.ones(4))
>>> rec = TrajectoryRecorder(log, mon)
>>> mon.place = "X5"
>>> _ = mon.check(Sample(0.0, np.zeros(4), np.zeros(4), True, np.zeros(3), 0.2, 0.0,
...                      np.array([0.05, 0, 0]), np.zeros(4)))
>>> rec.finish(0.0)
>>> audit(log.records)["same_as_run"]
True
"""

from __future__ import annotations

import base64
import math
import zlib
from dataclasses import asdict, fields

import numpy as np

from .errors import DataFileError
from .safety import SafetyLimits, SafetyMonitor, Sample

__all__ = ["TrajectoryRecorder", "audit", "verdict", "COLUMNS", "BATCH", "AUDITED_KEYS"]

COLUMNS = ("t", "q1", "q2", "q3", "q4", "qd1", "qd2", "qd3", "qd4", "drives_enabled",
           "spoon_x", "spoon_y", "spoon_z", "spoon_speed", "pitch", "mouth_x", "mouth_y", "mouth_z",
           "torque1", "torque2", "torque3", "torque4", "has_bowl", "bowl_x", "bowl_y", "bowl_z",
           "bowl_speed")
#: Samples per ``traj`` record.
BATCH = 500
#: The summary figures the audit recomputes and compares.
AUDITED_KEYS = ("violations", "violation_counts", "min_mouth_distance_m",
                "min_spoon_centre_distance_m", "peak_speed_near_face_mps", "peak_torque_ratio")


class TrajectoryRecorder:
    """Record every sample ``monitor`` judges into ``log`` (see the module notes)."""

    def __init__(self, log, monitor: SafetyMonitor, t: float = 0.0, batch: int = BATCH):
        self.log, self.monitor, self.batch = None, monitor, batch
        self._rows: list[list[float]] = []
        self._places: list[list] = []
        monitor.recorder = self
        if log is not None:
            self.bind(log, t)

    def bind(self, log, t: float = 0.0) -> None:
        """Start writing to ``log`` (samples judged before, e.g. while a real arm homed, follow).

        A recorder made with ``log=None`` keeps what the monitor judged until it is bound,
        so the log holds every sample behind the monitor's summary.
        """
        m = self.monitor
        self.log = log
        log.write("monitor", t, limits=asdict(m.limits), lower=[float(x) for x in m.lower],
                  upper=[float(x) for x in m.upper], capacity=[float(x) for x in m.capacity],
                  columns=list(COLUMNS))
        while len(self._rows) > self.batch:
            rows, places = self._rows, self._places
            self._rows, self._places = rows[:self.batch], _take(places, self.batch)
            self.flush()
            self._rows, self._places = rows[self.batch:], _drop(places, self.batch)
        if len(self._rows) >= self.batch:
            self.flush()

    def __call__(self, place, s: Sample) -> None:
        bowl = s.bowl_W is not None
        row = [s.t, *np.asarray(s.q, float), *np.asarray(s.qd, float), float(bool(s.drives_enabled)),
               *np.asarray(s.spoon_W, float), s.spoon_speed, s.pitch, *np.asarray(s.mouth_W, float),
               *np.asarray(s.torque, float), float(bowl),
               *(np.asarray(s.bowl_W, float) if bowl else (math.nan,) * 3),
               math.nan if s.bowl_speed is None else s.bowl_speed]
        self._rows.append(row)
        if self._places and self._places[-1][0] == place:
            self._places[-1][1] += 1
        else:
            self._places.append([place, 1])
        if len(self._rows) >= self.batch and self.log is not None:
            self.flush()

    def flush(self) -> None:
        if not self._rows or self.log is None:
            return
        a = np.asarray(self._rows, dtype="<f8")
        data = base64.b64encode(zlib.compress(a.tobytes(), 6)).decode("ascii")
        self.log.write("traj", float(a[-1, 0]), t0=float(a[0, 0]), t1=float(a[-1, 0]), n=len(a),
                       places=self._places, data=data)
        self._rows, self._places = [], []

    def finish(self, t: float) -> None:
        """Flush, detach, and write the monitor's own summary (the ``safety`` record)."""
        self.flush()
        self.monitor.recorder = None
        self.log.write("safety", t, summary=self.monitor.summary())


def _take(places, n):
    out, left = [], n
    for p, k in places:
        if left <= 0:
            break
        out.append([p, min(k, left)])
        left -= k
    return out


def _drop(places, n):
    out, left = [], n
    for p, k in places:
        if left >= k:
            left -= k
            continue
        out.append([p, k - left])
        left = 0
    return out


def _fail(where, expected, found):
    raise DataFileError(None, where, expected, found)


def _samples(records):
    ncol = len(COLUMNS)
    for rec in records:
        if rec.get("kind") != "traj":
            continue
        where = f"traj record {rec.get('seq')}"
        try:
            raw = zlib.decompress(base64.b64decode(rec["data"], validate=True), bufsize=ncol * 8 * BATCH)
            a = np.frombuffer(raw, dtype="<f8").reshape(-1, ncol)
            places = [(str(p), int(k)) for p, k in rec["places"]]
        except (KeyError, TypeError, ValueError, zlib.error) as exc:
            _fail(where, "base64 zlib float64 rows and run-length places", type(exc).__name__)
        if len(a) != rec.get("n") or sum(k for _, k in places) != len(a) or len(a) > BATCH:
            _fail(where, f"{rec.get('n')} rows and as many places", f"{len(a)} rows")
        i = 0
        for place, k in places:
            for r in a[i:i + k]:
                has_bowl = r[22] > 0.5
                yield place, Sample(float(r[0]), r[1:5].copy(), r[5:9].copy(), bool(r[9] > 0.5),
                                    r[10:13].copy(), float(r[13]), float(r[14]), r[15:18].copy(),
                                    r[18:22].copy(), bowl_W=r[23:26].copy() if has_bowl else None,
                                    bowl_speed=float(r[26]) if has_bowl else None)
            i += k


def audit(records) -> dict:
    """Recompute P10–P13 and the safety figures from a log's records.

    Returns ``{"samples", "summary", "run_summary", "same_as_run", "differences"}``;
    ``run_summary`` is the log's ``safety`` record (``None`` if the log has
    none, e.g. a run that crashed), ``same_as_run`` whether the :func:`verdict`
    and every figure of :data:`AUDITED_KEYS` are equal (``differences`` names
    those that are not).

    Raises
    ------
    DataFileError
        When the log has no ``monitor`` record (it was not written by a meal
        runner that records the trajectory) or a record is malformed.
    """
    setup = next((r for r in records if r.get("kind") == "monitor"), None)
    if setup is None:
        _fail("the log", "a 'monitor' record (a meal log that records its trajectory)", "none")
    if setup.get("columns") != list(COLUMNS):
        _fail(f"monitor record {setup.get('seq')}", f"columns {', '.join(COLUMNS)}",
              str(setup.get("columns"))[:60])
    try:
        known = {f.name for f in fields(SafetyLimits)}
        lim = {k: v for k, v in dict(setup["limits"]).items() if k in known}
        if "level_places" in lim:
            lim["level_places"] = tuple(lim["level_places"])
        limits = SafetyLimits(**lim)
        mon = SafetyMonitor(limits, np.asarray(setup["lower"], float), np.asarray(setup["upper"], float),
                            np.asarray(setup["capacity"], float))
    except (KeyError, TypeError, ValueError) as exc:
        _fail(f"monitor record {setup.get('seq')}", "the safety limits, joint limits and capacities",
              type(exc).__name__)
    n = 0
    for place, s in _samples(records):
        mon.place = place
        mon.check(s)
        n += 1
    mine = mon.summary()
    run = next((r.get("summary") for r in records if r.get("kind") == "safety"), None)
    if run is not None and not isinstance(run, dict):
        _fail("safety record", "a summary object", type(run).__name__)
    diffs = [] if run is None else [k for k in AUDITED_KEYS if run.get(k) != mine.get(k)]
    if run is not None and verdict(run) != verdict(mine):
        diffs.insert(0, "verdict")
    return {"samples": n, "summary": mine, "run_summary": run, "verdict": verdict(mine),
            "run_verdict": None if run is None else verdict(run),
            "same_as_run": run is not None and not diffs, "differences": diffs}


def verdict(summary: dict) -> str:
    """``pass``, or ``fail:`` and the properties violated (P10-P13), of a safety summary."""
    vs = summary.get("violations")
    if not isinstance(vs, list) or any(not isinstance(v, dict) for v in vs):
        return "unreadable"
    props = sorted({str(v.get("property")) for v in vs})
    return "pass" if not props else "fail: " + ", ".join(props)
