"""Per-person profiles and each person's meal history, in one SQLite file (stdlib ``sqlite3``).

A profile holds one person's settings; every setting left empty (NULL) keeps the value of the
data files (``models/scenario.yaml``, ``models/panel.yaml``, ...).  The schema (docs/panel.md,
"Profiles") is two tables:

``profiles``  one row per person: ``name`` (the key) and the columns of :data:`FIELDS`
``meals``     one row per meal: ``profile``, ``started`` / ``ended`` (UTC, ISO 8601),
              ``command`` (simulate, run, serve), ``bites_requested``, ``bites_delivered``,
              ``duration_s`` (the plant's time), ``pauses``, ``faults`` (a JSON list of plant
              fault events), ``final_place``, ``log`` (the supervisor log's path)

The file is data a person may edit with any SQLite tool, so every row is checked when it is
read, like every data file: a value outside its range is a :class:`~robobk.errors.DataFileError`
naming the file, the profile and the column (exit 2, nothing moves).  The ranges that depend on
the arm and the meal (the stand-off beyond P12's keep-out, the approach under the near-face
governor, the overall speed under the verified scenario's) are checked by
:func:`envelope_check` with the same functions every meal passes before it runs
(:func:`robobk.meal.plan_meal` applies a profile and runs them on the result).

>>> import tempfile, os
>>> db = ProfileStore(os.path.join(tempfile.mkdtemp(), "p.sqlite"))
>>> db.add(Profile("ann", bites=2, stand_off_mm=70.0))
>>> db.get("ann").bites, [p.name for p in db.list()]
(2, ['ann'])
>>> db.add(Profile("bob", bites=0))
Traceback (most recent call last):
...
robobk.errors.DataFileError: ...p.sqlite (profile 'bob'), column bites: expected a whole number within 1..1000, found 0
"""

from __future__ import annotations

import json
import math
import os
import re
import sqlite3
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from ..errors import DataFileError

__all__ = ["FIELDS", "Profile", "ProfileStore", "default_db", "envelope_check", "meal_record",
           "apply_to_scenario", "panel_config_for", "NAME_RE"]

#: A profile's name: what a caregiver types (letters, digits, space, ``_ . -``; 1-40).
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9 _.\-]{0,39}$")

#: column -> (kind, low, high, low exclusive, meaning).  The fixed ranges; the arm's
#: envelope is :func:`envelope_check`'s.
FIELDS = {
    "bites": ("int", 1, 1000, False, "bites per meal (as --bites; serve: at most the bowl's "
                                     "settings.max_bites)"),
    "stand_off_mm": ("float", 0.0, 300.0, True, "where the spoon waits before the mouth "
                                                "(scenario feeding.stand_off_mm)"),
    "approach_speed_mm_s": ("float", 0.0, 50.0, True, "the straight approach's speed "
                                                      "(scenario feeding.linear_speed_mm_s)"),
    "speed_scale": ("float", 0.0, 1.0, True, "the arm's speed, a fraction of its joint limits "
                                             "(scenario feeding.speed_scale)"),
    "eye_distance_mm": ("float", 40.0, 80.0, False, "the person's eye spacing, which places the "
                                                    "mouth from pixels (panel settings)"),
    "mouth_open": ("bool", None, None, False, "open your mouth for the next bite (--mouth-open)"),
    "voice": ("bool", None, None, False, "voice commands on"),
    "scan_s": ("float", 0.0, 10.0, True, "single-switch scan period (panel single_switch.scan_s)"),
    "long_press_s": ("float", 0.0, 3.0, True, "a switch held this long presses Stop "
                                              "(panel single_switch.long_press_s, at most 3 s)"),
}

_SCHEMA = """
CREATE TABLE IF NOT EXISTS profiles (
    name TEXT PRIMARY KEY,
    bites INTEGER, stand_off_mm REAL, approach_speed_mm_s REAL, speed_scale REAL,
    eye_distance_mm REAL, mouth_open INTEGER, voice INTEGER, scan_s REAL, long_press_s REAL,
    created TEXT NOT NULL, updated TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS meals (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    profile TEXT NOT NULL REFERENCES profiles(name) ON DELETE CASCADE,
    started TEXT NOT NULL, ended TEXT NOT NULL, command TEXT NOT NULL,
    bites_requested INTEGER NOT NULL, bites_delivered INTEGER NOT NULL,
    duration_s REAL NOT NULL, pauses INTEGER NOT NULL, faults TEXT NOT NULL,
    final_place TEXT NOT NULL, log TEXT
);
"""
SCHEMA_VERSION = 1


def default_db() -> Path:
    """``$ROBOBK_PROFILES``, else ``$XDG_DATA_HOME/robobk/profiles.sqlite`` (``~/.local/share``)."""
    env = os.environ.get("ROBOBK_PROFILES")
    if env:
        return Path(env)
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local", "share")
    return Path(base) / "robobk" / "profiles.sqlite"


@dataclass(frozen=True)
class Profile:
    """One person's settings; ``None``: the data files' value."""

    name: str
    bites: int | None = None
    stand_off_mm: float | None = None
    approach_speed_mm_s: float | None = None
    speed_scale: float | None = None
    eye_distance_mm: float | None = None
    mouth_open: bool | None = None
    voice: bool | None = None
    scan_s: float | None = None
    long_press_s: float | None = None
    #: where it was read (for messages): "FILE (profile 'NAME')"
    source: str | None = None

    def settings(self) -> dict:
        """The settings that are set (no name, no source)."""
        return {k: v for k, v in asdict(self).items() if k in FIELDS and v is not None}


def _check_value(name: str, value, where: str):
    kind, lo, hi, lo_ex, _ = FIELDS[name]
    if value is None:
        return None
    if kind == "bool":
        if value in (0, 1) and not isinstance(value, float):
            return bool(value)
        raise DataFileError(where, f"column {name}", "true or false (1 or 0)", repr(value))
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DataFileError(where, f"column {name}", "a number", repr(value))
    if kind == "int":
        if int(value) != value or not lo <= value <= hi:
            raise DataFileError(where, f"column {name}", f"a whole number within {lo}..{hi}",
                                repr(value))
        return int(value)
    ok = math.isfinite(value) and (value > lo if lo_ex else value >= lo) and value <= hi
    if not ok:
        rng = f"{'more than' if lo_ex else 'at least'} {lo:g} and at most {hi:g}"
        raise DataFileError(where, f"column {name}", f"a number {rng}", repr(value))
    return float(value)


def validate(profile: Profile, where: str) -> Profile:
    """``profile`` with each value checked against :data:`FIELDS` (DataFileError otherwise)."""
    if not isinstance(profile.name, str) or not NAME_RE.match(profile.name):
        raise DataFileError(where, "column name", "1-40 letters, digits, spaces or _ . - "
                            "(starting with a letter or digit)", repr(profile.name))
    vals = {k: _check_value(k, getattr(profile, k), where) for k in FIELDS}
    return replace(profile, source=where, **vals)


class ProfileStore:
    """The profiles and meal histories in the SQLite file ``path`` (created on first write)."""

    def __init__(self, path=None, create: bool = True):
        self.path = Path(path) if path is not None else default_db()
        if not create and not self.path.is_file():
            raise DataFileError(str(self.path), None, "a profiles database (robobk profile add)",
                                "no such file")
        if create:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self.db = sqlite3.connect(str(self.path))
            self.db.execute("PRAGMA foreign_keys = ON")
            ver = self.db.execute("PRAGMA user_version").fetchone()[0]
            if ver not in (0, SCHEMA_VERSION):
                raise DataFileError(str(self.path), "PRAGMA user_version",
                                    f"schema version {SCHEMA_VERSION}", str(ver))
            self.db.executescript(_SCHEMA)
            self.db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            self.db.commit()
        except sqlite3.DatabaseError as exc:
            raise DataFileError(str(self.path), None, "an SQLite profiles database",
                                f"{type(exc).__name__}: {exc}") from None

    def close(self) -> None:
        self.db.close()

    def where(self, name: str) -> str:
        return f"{self.path} (profile {name!r})"

    # ------------------------------------------------------------------ profiles
    def add(self, profile: Profile, replace_existing: bool = False) -> None:
        p = validate(profile, self.where(profile.name))
        if not replace_existing and self._row(p.name) is not None:
            raise DataFileError(self.where(p.name), None, "a new profile's name "
                                "(robobk profile set changes one)", "a profile of that name")
        now = _now()
        cols = list(FIELDS)
        vals = [getattr(p, k) for k in cols]
        old = self._row(p.name)
        created = old["created"] if old is not None else now
        with self.db:
            self.db.execute(
                f"INSERT OR REPLACE INTO profiles (name, {', '.join(cols)}, created, updated) "
                f"VALUES ({', '.join('?' * (len(cols) + 3))})", [p.name, *vals, created, now])

    def update(self, name: str, **values) -> Profile:
        """Change some settings (``None`` clears one: the files' value again)."""
        p = self.get(name)
        new = replace(p, **values)
        self.add(new, replace_existing=True)
        return self.get(name)

    def _row(self, name: str):
        cur = self.db.execute("SELECT * FROM profiles WHERE name = ?", (name,))
        row = cur.fetchone()
        if row is None:
            return None
        return dict(zip([c[0] for c in cur.description], row))

    def get(self, name: str) -> Profile:
        row = self._row(name)
        if row is None:
            have = ", ".join(self.names()) or "none"
            raise DataFileError(str(self.path), f"profile {name!r}",
                                f"the name of a stored profile ({have})", "no such profile")
        return validate(Profile(row["name"], **{k: row[k] for k in FIELDS}), self.where(name))

    def names(self) -> list[str]:
        return [r[0] for r in self.db.execute("SELECT name FROM profiles ORDER BY name")]

    def list(self) -> list[Profile]:
        return [self.get(n) for n in self.names()]

    def remove(self, name: str) -> None:
        self.get(name)
        with self.db:
            self.db.execute("DELETE FROM profiles WHERE name = ?", (name,))

    # ------------------------------------------------------------------ history
    def add_meal(self, name: str, record: dict) -> None:
        self.get(name)
        cols = ("started", "ended", "command", "bites_requested", "bites_delivered", "duration_s",
                "pauses", "faults", "final_place", "log")
        row = dict(record, faults=json.dumps(list(record.get("faults", ()))))
        with self.db:
            self.db.execute(f"INSERT INTO meals (profile, {', '.join(cols)}) VALUES "
                            f"({', '.join('?' * (len(cols) + 1))})",
                            [name, *[row.get(c) for c in cols]])

    def meals(self, name: str, limit: int = 20) -> list[dict]:
        """The person's latest meals, newest first."""
        cur = self.db.execute("SELECT * FROM meals WHERE profile = ? ORDER BY id DESC LIMIT ?",
                              (name, int(limit)))
        names = [c[0] for c in cur.description]
        out = []
        for row in cur.fetchall():
            d = dict(zip(names, row))
            d["faults"] = json.loads(d["faults"] or "[]")
            out.append(d)
        return out


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


# ---------------------------------------------------------------------- the envelope
def apply_to_scenario(profile: Profile, scenario, params):
    """The scenario with the profile's stand-off, approach speed and speed scale, each checked
    against what the verification assumed: the approach at most the near-face governor's
    speed (``feeding.near_face_speed_mps``, under P12's limit), the speed scale at most the
    scenario's own (the speed the safety campaign ran).  The stand-off is then checked by
    :func:`robobk.meal.check_stand_off` on the result (``plan_meal``)."""
    where = profile.source or f"profile {profile.name!r}"
    f = scenario.feeding
    fe = {}
    if profile.approach_speed_mm_s is not None:
        gov = params.near_face_speed_mps * 1000.0
        if profile.approach_speed_mm_s > gov + 1e-9:
            raise DataFileError(where, "column approach_speed_mm_s",
                                f"at most the near-face governor's {gov:g} mm/s "
                                "(models/supervisor.yaml feeding.near_face_speed_mps, under P12's "
                                "limit)", f"{profile.approach_speed_mm_s:g} mm/s")
        fe["linear_speed_mm_s"] = profile.approach_speed_mm_s
    if profile.speed_scale is not None:
        if profile.speed_scale > f.speed_scale + 1e-12:
            raise DataFileError(where, "column speed_scale",
                                f"at most the scenario's verified feeding.speed_scale "
                                f"({f.speed_scale:g})", f"{profile.speed_scale:g}")
        fe["speed_scale"] = profile.speed_scale
    if profile.stand_off_mm is not None:
        fe["stand_off_mm"] = profile.stand_off_mm
    return replace(scenario, feeding=replace(f, **fe)) if fe else scenario


def envelope_check(profile: Profile, scenario=None, supervisor=None) -> None:
    """Every range a meal with ``profile`` would be refused for (DataFileError naming the
    profile): its scenario overrides (:func:`apply_to_scenario`) and the stand-off beyond
    P12's keep-out (:func:`robobk.meal.check_stand_off`, as before every meal), on the
    given scenario and supervisor files (default: the shipped ones)."""
    from ..config.scenario import default_scenario, load_scenario
    from ..config.urdf import check_spoon_geometry
    from ..feeding.actions import load_feeding_params
    from ..kinematics.arm import load_arm
    from ..meal import check_stand_off
    from ..safety import load_safety_limits

    sc = load_scenario(scenario) if scenario is not None else default_scenario()
    params = load_feeding_params(supervisor)
    limits = load_safety_limits(supervisor)
    sc = apply_to_scenario(profile, sc, params)
    reach = check_spoon_geometry(sc, limits, load_arm(sc.path("arm")), scenario)
    check_stand_off(sc, limits, reach, profile.source or f"profile {profile.name!r}",
                    params.placement_error_mm)


def panel_config_for(profile: Profile, panel):
    """The panel's configuration with the person's switch timings, and their eye spacing
    checked against the panel's ``settings.eye_distance_mm`` (DataFileError otherwise)."""
    where = profile.source or f"profile {profile.name!r}"
    if profile.eye_distance_mm is not None:
        lo, hi = panel.settings.eye_distance_mm
        if not lo <= profile.eye_distance_mm <= hi:
            raise DataFileError(where, "column eye_distance_mm",
                                f"within the panel's settings.eye_distance_mm ({lo:g} to {hi:g} mm)",
                                f"{profile.eye_distance_mm:g} mm")
    sw = {k: getattr(profile, k) for k in ("scan_s", "long_press_s") if getattr(profile, k) is not None}
    return replace(panel, single_switch=replace(panel.single_switch, **sw)) if sw else panel


# ---------------------------------------------------------------------- a meal's record
def meal_record(sup, meal, command: str, started: float, log=None, since_fired: int = 0,
                since_t: float = 0.0) -> dict:
    """The ``meals`` row of a meal the supervisor ``sup`` ran (``started``: wall time.time());
    ``since_fired`` / ``since_t``: where in the supervisor's firings and plant time the meal
    began (a panel runs several meals on one supervisor)."""
    from ..meal import FAULT_EVENTS

    hold = {p for p, a in sup.bindings.items() if a == "hold_for_confirmation"}
    stop = {p for p, a in sup.bindings.items() if a == "emergency_stop"}
    net = sup.net
    pauses = 0
    for name in sup.fired[since_fired:]:
        t = net.transition(name)
        ins, outs = {p for p, _ in t.inputs}, {p for p, _ in t.outputs}
        if outs & hold and not ins & (hold | stop):
            pauses += 1
    faults = [ev.name for ev in sup.plant_events if ev.name in FAULT_EVENTS and ev.time >= since_t]
    return {"started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)), "ended": _now(),
            "command": command, "bites_requested": int(meal.bites),
            "bites_delivered": int(meal.bites_delivered),
            "duration_s": round(float(sup.now()) - since_t, 2),
            "pauses": pauses, "faults": faults, "final_place": sup.place,
            "log": None if log is None else str(log)}

