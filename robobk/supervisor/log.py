"""The supervisor's append-only JSONL log.

One JSON object per line.  Every record carries ``seq`` (record number),
``mono`` (``time.monotonic()``), ``wall`` (Unix time), ``t`` (plant time) and
``kind``:

``start``
    The run's header: net name, file and SHA-256, places, P-invariant basis,
    emergency label, and free ``meta`` (scenario, seed, person script...).
``fire``
    An event fired a transition: ``event`` {signal, source, seq, data},
    ``transition``, ``marking`` after, ``plant`` snapshot.
``reject``
    An event the marking does not enable (or, with ``reason: ambiguous``,
    enables more than one transition; or ``reason: halted`` after the
    supervisor refused to continue): ``event``, ``marking``, ``plant``.
``plant``
    A plant event (``name``, ``time``, ``data``).
``forced``
    The marking broke an invariant (``reason: invariant``) or the net could not
    take an emergency event (``reason: emergency not enabled``); the supervisor
    forced the emergency marking: ``reason``, ``broken``, ``marking`` before and after.
``end``
    Final marking and counters.

The file is opened in append mode and flushed after every record, so a crash
leaves every record written before it.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from ..errors import DataFileError

__all__ = ["JsonlLog", "MemoryLog", "read_log"]


class JsonlLog:
    """Append records to a JSONL file (``None`` path: keep nothing)."""

    def __init__(self, path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "a", encoding="utf-8")
        self._seq = 0

    def write(self, kind: str, t: float, **fields) -> dict:
        self._seq += 1
        rec = {"seq": self._seq, "kind": kind, "mono": time.monotonic(), "wall": time.time(), "t": t}
        rec.update(fields)
        self._f.write(json.dumps(rec, separators=(",", ":"), default=_default) + "\n")
        self._f.flush()
        return rec

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()


class MemoryLog:
    """The same records, kept in a list (for tests, replay and benchmarks)."""

    def __init__(self):
        self.records: list[dict] = []

    def write(self, kind: str, t: float, **fields) -> dict:
        rec = {"seq": len(self.records) + 1, "kind": kind, "mono": time.monotonic(),
               "wall": time.time(), "t": t}
        rec.update(fields)
        self.records.append(rec)
        return rec

    def close(self) -> None:
        pass


def _default(obj):
    try:
        import numpy as np

        if isinstance(obj, np.generic):
            return obj.item()
        if isinstance(obj, np.ndarray):
            return obj.tolist()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(obj, (set, frozenset, tuple)):
        return list(obj)
    return str(obj)


def read_log(path) -> list[dict]:
    """Read a JSONL log; a malformed line raises :class:`DataFileError` naming it."""
    p = Path(path)
    if p.is_dir():
        raise DataFileError(str(p), None, "a log file", "a directory")
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataFileError(str(p), None, "an existing log file", "no such file") from None
    except UnicodeDecodeError:
        raise DataFileError(str(p), None, "UTF-8 JSON lines", "bytes that are not UTF-8") from None
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise DataFileError(str(p), f"line {i}", "one JSON object per line", exc.msg) from None
        if not isinstance(rec, dict) or "kind" not in rec:
            raise DataFileError(str(p), f"line {i}", "a record with a 'kind'", line[:60])
        _check_record(rec, str(p), i)
        out.append(rec)
    if not out or out[0]["kind"] != "start":
        raise DataFileError(str(p), "line 1", "a 'start' record first", "no start record")
    return out


#: Keys (and their JSON types) that the records replay reads must carry.
_REQUIRED = {
    "fire": {"event": dict, "transition": str, "marking": dict},
    "reject": {"event": dict, "reason": str},
    "forced": {"marking_before": dict},
}


def _check_record(rec, path, line) -> None:
    for key, typ in _REQUIRED.get(rec["kind"], {}).items():
        if not isinstance(rec.get(key), typ):
            raise DataFileError(path, f"line {line}", f"a {rec['kind']!r} record with {key!r} "
                                f"({typ.__name__})", "no such key" if key not in rec
                                else f"{type(rec[key]).__name__} {rec[key]!r}"[:80])
    if "event" in _REQUIRED.get(rec["kind"], {}) and not isinstance(rec["event"].get("signal"), str):
        raise DataFileError(path, f"line {line}", "an event with a 'signal' (string)",
                            repr(rec["event"])[:80])
