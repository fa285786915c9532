"""The supervisor's JSONL log: append-only, chained under the installation's key.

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
``traj``, ``monitor``, ``safety``
    The trajectory the safety monitor judged, its set-up and its summary
    (written by the meal runner; see :mod:`robobk.audit`).

The file is written once, never appended to (an existing file is refused),
and flushed after every record, so a crash leaves every record written before it.

A keyed chain (format ``robobk-log/3``)
---------------------------------------
Every line ends with ``"h"``, the HMAC-SHA256 (hex) under the installation's
log key (:mod:`robobk.supervisor.logkey`) of the previous record's ``h``
followed by the line's own bytes up to that key (the JSON object without
``h``); the first record chains from :data:`GENESIS` and names the key by its
id (``key_id``).  Changing, removing, reordering or appending a record breaks
the chain at that record, and without the key nobody can recompute it;
:func:`verify_chain` names the record, and says whether the log ended with its
``end`` record.  A ``robobk-log/2`` log (a SHA-256 chain, no key) is still
checked, but is never authenticated.  ``docs/supervisor-log.md`` documents
the format and the key.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import re
import time
from dataclasses import dataclass
from pathlib import Path

from typing import Any, Optional

from pydantic import BaseModel, ConfigDict, ValidationError

from petri import limits as L
from petri.errors import NetFileError
from petri.yamlio import type_name

from ..errors import DataFileError
from . import logkey

__all__ = ["JsonlLog", "MemoryLog", "read_log", "verify_chain", "ChainCheck", "seal", "dump_log",
           "LOG_FORMAT", "UNKEYED_FORMAT", "GENESIS"]

LOG_FORMAT = "robobk-log/3"
#: The format before the chain had a key (read, never authenticated).
UNKEYED_FORMAT = "robobk-log/2"
#: The ``h`` the first record chains from.
GENESIS = hashlib.sha256(LOG_FORMAT.encode("ascii")).hexdigest()
_GENESIS_UNKEYED = hashlib.sha256(UNKEYED_FORMAT.encode("ascii")).hexdigest()
_SEAL = re.compile(rb',"h":"([0-9a-f]{64})"\}\s*$')
_KEY_ID = re.compile(rb'"key_id":"([0-9a-f]{16})"')


def _mac(key: bytes, prev: str, body: bytes) -> str:
    """A record's ``h``: HMAC-SHA256 under ``key`` of the previous ``h`` and the record's bytes."""
    return hmac.new(key, prev.encode("ascii") + body, hashlib.sha256).hexdigest()


def _sha(prev: str, body: bytes) -> str:
    """A ``robobk-log/2`` record's ``h`` (no key)."""
    return hashlib.sha256(prev.encode("ascii") + body).hexdigest()


def seal(body: str, prev: str, key: bytes) -> tuple[str, str]:
    """The line for ``body`` (compact JSON of one object) chained after ``prev`` under
    ``key``; and its ``h``."""
    h = _mac(key, prev, body.encode("utf-8"))
    return body[:-1] + f',"h":"{h}"}}', h


def _header(key: bytes) -> dict:
    return {"format": LOG_FORMAT, "key_id": logkey.key_id(key)}


def dump_log(records, path, key: bytes | None = None) -> str:
    """Write ``records`` (dicts, e.g. a :class:`MemoryLog`'s) as a chained log file; returns the head.

    The chain is keyed with ``key`` (default: the installation's, created if
    missing); the first record gets the format and the key's id.  Only a holder
    of the key can write a log that :func:`verify_chain` accepts under it.
    """
    key = logkey.load_key(create=True) if key is None else key
    prev, lines = GENESIS, []
    for i, r in enumerate(records):
        rec = {k: v for k, v in r.items() if k != "h"}
        if i == 0:
            rec.update(_header(key))
        body = json.dumps(rec, separators=(",", ":"), default=_default)
        line, prev = seal(body, prev, key)
        lines.append(line)
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return prev


class JsonlLog:
    """Write records chained under the installation's log key to a new JSONL file."""

    def __init__(self, path, key: bytes | None = None):
        self.path = self.check_path(path)
        self._key = logkey.load_key(create=True) if key is None else key
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "w", encoding="utf-8")
        self._seq = 0
        self._prev = GENESIS
        self.head = GENESIS

    @staticmethod
    def check_path(path) -> Path:
        """``path`` if a new log can be written there, and the installation's log key, if
        there is one, is usable; else :class:`DataFileError` (nothing created)."""
        p = Path(path)
        if p.is_dir():
            raise DataFileError(str(p), None, "a log file path", "a directory")
        if p.exists() and (not p.is_file() or p.stat().st_size > 0):
            raise DataFileError(str(p), None, "a new log file (a log is never appended to)",
                                f"an existing file of {p.stat().st_size} bytes" if p.is_file()
                                else "an existing special file")
        parent = next((q for q in p.absolute().parents if q.exists()), None)
        if parent is not None and not parent.is_dir():
            raise DataFileError(str(p), None, "a log file in a directory", f"{parent} is not a directory")
        logkey.load_key()            # an unusable key file is refused here, before any run
        return p

    def write(self, kind: str, t: float, **fields) -> dict:
        self._seq += 1
        rec = {"seq": self._seq, "kind": kind, "mono": time.monotonic(), "wall": time.time(), "t": t}
        if self._seq == 1:
            rec.update(_header(self._key))
        rec.update(fields)
        rec.pop("h", None)
        line, self._prev = seal(json.dumps(rec, separators=(",", ":"), default=_default), self._prev,
                                self._key)
        self.head = self._prev
        self._f.write(line + "\n")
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


@dataclass
class ChainCheck:
    """The verdict of :func:`verify_chain`.

    ``ok`` is true when every record is intact and in place; otherwise
    ``record`` (1-based line number) names the first one that is not and
    ``problem`` says how.  ``ended_cleanly``: the last record is the ``end``
    record.  ``head`` is the last record's ``h``.  ``authenticated``: the
    chain is keyed with this installation's key (``key_id``); a
    ``robobk-log/2`` log, which has no key, never is.
    """

    ok: bool
    records: int
    ended_cleanly: bool
    head: str
    record: int | None = None
    problem: str | None = None
    authenticated: bool = False
    key_id: str | None = None

    def describe(self) -> str:
        if not self.ok:
            what = ("log not authenticated" if self.problem.startswith("sealed with another key")
                    else "log tampered")
            return f"{what}: record {self.record}: {self.problem}"
        end = ("ended cleanly" if self.ended_cleanly else
               "did NOT end cleanly: no end record (the run stopped early, or records were cut "
               "from the end)")
        if not self.authenticated:
            return (f"UNAUTHENTICATED: a {UNKEYED_FORMAT} log, chained without a key, so whoever "
                    f"could write the file could have edited and re-sealed it; its SHA-256 chain is "
                    f"intact: {self.records} records, {end}")
        return f"keyed chain intact (key {self.key_id}): {self.records} records, {end}"


def _lines(path) -> list[bytes]:
    data = L.read_bounded(path, "a log file")
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    return lines


def verify_chain(path, key: bytes | None = None) -> ChainCheck:
    """Check the chain of a log file, record by record (no JSON is trusted first).

    A ``robobk-log/3`` log is checked under ``key`` (default: the
    installation's, :func:`robobk.supervisor.logkey.load_key`); a
    ``robobk-log/2`` log's SHA-256 chain is checked, and the verdict is not
    ``authenticated``.  A log whose first record is sealed under neither is
    *record 1: sealed with another key* when it names a key id other than
    this installation's (both ids are given), else *record 1: altered*.

    Raises
    ------
    DataFileError
        When the log carries no chain at all, or it names a key and this
        installation has none (or its key file is unusable).
    """
    lines = _lines(path)
    if not lines or not _SEAL.search(lines[0]):
        raise DataFileError(str(path), "line 1", f"a chained log ({LOG_FORMAT}: every record "
                            'ends with "h")', "a first record without one" if lines else "an empty file")
    m = _SEAL.search(lines[0])
    first, h1 = lines[0][:m.start()] + b"}", m.group(1).decode("ascii")
    named = _KEY_ID.search(first)
    named = named.group(1).decode("ascii") if named else None
    if _sha(_GENESIS_UNKEYED, first) == h1:
        return _walk(lines, _GENESIS_UNKEYED, _sha, None)
    if key is None:
        key = logkey.load_key()
    if key is None and named is None:      # names no key: a damaged robobk-log/2 record 1
        return _walk(lines, _GENESIS_UNKEYED, _sha, None)
    if key is None:
        raise DataFileError(str(path), "line 1", f"this installation's log key at "
                            f"{logkey.key_path()} (or {logkey.ENV} naming the key file) to check "
                            f"the log with", "no key file" + (f"; the log was sealed with key "
                                                              f"{named}" if named else ""))
    mine = logkey.key_id(key)
    check = _walk(lines, GENESIS, lambda prev, body: _mac(key, prev, body), mine)
    if not check.ok and check.record == 1 and named is not None and named != mine:
        check.problem = (f"sealed with another key: the log names key {named}, this "
                         f"installation's key ({logkey.key_path()}) is {mine}; set "
                         f"{logkey.ENV} to the file of key {named} to check it")
    return check


def _walk(lines, genesis, mac, key_id) -> ChainCheck:
    prev, seen = genesis, {genesis: 0}
    kinds = []

    def broken(i, problem):
        return ChainCheck(False, len(lines), False, prev, i, problem, key_id is not None, key_id)

    for i, raw in enumerate(lines, 1):
        m = _SEAL.search(raw)
        if not m:
            return broken(i, "altered (its chain hash is missing or damaged)")
        body = raw[:m.start()] + b"}"
        h = m.group(1).decode("ascii")
        if mac(prev, body) != h:
            after = next((k for hk, k in seen.items() if mac(hk, body) == h), None)
            if after is None:
                seq = re.match(rb'\{"seq":([0-9]{1,19}),', body)
                n = int(seq.group(1)) if seq else None
                if n is not None and n > i:
                    return broken(i, f"out of place: it is record {n} of the run, so records before "
                                     "it were removed or moved")
                if n is not None and n < i:
                    return broken(i, f"out of place: it is record {n} of the run, repeated or moved")
                return broken(i, "altered (its content does not match its chain hash)")
            if after < i - 1:
                return broken(i, f"out of place: it follows record {after}, so a record before it "
                                 "was removed or moved")
            return broken(i, "out of place (records were reordered)")
        if kinds and kinds[-1] == b"end":
            return broken(i, "appended after the end record")
        kind = re.search(rb'"kind":"([a-z_]+)"', body)
        kinds.append(kind.group(1) if kind else b"")
        seen[h] = i
        prev = h
    return ChainCheck(True, len(lines), kinds[-1] == b"end", prev, None, None, key_id is not None,
                      key_id)


def _bounded_int(text: str) -> int:
    return L.parse_int(text, None, None, "an integer")


def read_log(path) -> list[dict]:
    """Read a JSONL log; a malformed line raises :class:`DataFileError` naming it.

    Limits: :data:`~petri.limits.MAX_FILE_BYTES`, :data:`~petri.limits.MAX_LOG_LINE_BYTES`
    per record, 64-bit integers, JSON nesting Python can parse.  Messages
    quote at most :data:`~petri.limits.EXCERPT_CHARS` characters of a record.
    """
    p = Path(path)
    out = []
    for i, raw in enumerate(_lines(p), 1):
        if not raw.strip():
            continue
        if len(raw) > L.MAX_LOG_LINE_BYTES:
            raise DataFileError(str(p), f"line {i}", f"a record of at most {L.MAX_LOG_LINE_BYTES} bytes",
                                f"{len(raw)} bytes")
        try:
            line = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise DataFileError(str(p), f"line {i}", "UTF-8 JSON lines", "bytes that are not UTF-8") from None
        try:
            rec = json.loads(line, parse_int=_bounded_int)
        except json.JSONDecodeError as exc:
            raise DataFileError(str(p), f"line {i}", "one JSON object per line", exc.msg) from None
        except RecursionError:
            raise DataFileError(str(p), f"line {i}", "JSON nested a few levels deep",
                                "nesting too deep to read") from None
        except NetFileError as exc:
            raise DataFileError(str(p), f"line {i}", exc.expected, exc.found) from None
        if not isinstance(rec, dict) or "kind" not in rec:
            raise DataFileError(str(p), f"line {i}", "a record with a 'kind'", L.excerpt(line))
        _check_record(rec, str(p), i)
        out.append(rec)
    if not out or out[0]["kind"] != "start":
        raise DataFileError(str(p), "line 1", "a 'start' record first", "no start record")
    return out


class _Event(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    signal: str
    source: Optional[str] = None
    data: Optional[dict[str, Any]] = None


class _Fire(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    event: _Event
    transition: str
    marking: dict[str, int]


class _Reject(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    event: _Event
    reason: str
    marking: Optional[dict[str, int]] = None


class _Forced(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    reason: str = "invariant"
    marking_before: dict[str, int]


class _Start(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    net_file: Optional[str] = None
    net_sha256: Optional[str] = None
    emergency_label: Optional[str] = None
    meta: Optional[dict[str, Any]] = None


#: The model of each record kind replay reads (other kinds are carried, not read).
_MODELS = {"fire": _Fire, "reject": _Reject, "forced": _Forced, "start": _Start}


def _check_record(rec, path, line) -> None:
    model = _MODELS.get(rec["kind"]) if isinstance(rec["kind"], str) else None
    if not isinstance(rec["kind"], str):
        raise DataFileError(path, f"line {line}", "a record whose 'kind' is a string", L.excerpt(rec["kind"]))
    if model is None:
        return
    try:
        model.model_validate(rec)
    except ValidationError as exc:
        e = exc.errors(include_url=False)[0]
        key = ".".join(str(k) for k in e["loc"])
        found = "no such key" if e["type"] == "missing" else type_name(e.get("input"))
        raise DataFileError(path, f"line {line}", f"a {rec['kind']!r} record with {key!r} "
                            f"({e['msg'].replace('Input should be ', '').replace('Field required', 'present')})",
                            found) from None
