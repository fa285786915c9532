"""The web panel's data (``models/panel.yaml``): its controls, heartbeat, switch and mouth timings.

A control is a button: an ``id``, its accessible ``name`` and what it ``offers``:
place → the signal it posts there (``"*"`` for any place the net enables it).  The
file is checked against the net it will drive: every place and signal must exist, the
Stop control posts the emergency signal wherever the net enables it, no control posts a
signal only the robot's own detectors may post (:data:`DETECTOR_SIGNALS`), and the
heartbeat covers at least the places P11 judges (the spoon near the face) and posts the
pause or the emergency signal there.  Timings and the eye-spacing limits are bounded
(:data:`HEARTBEAT_MAX_S`, :data:`LONG_PRESS_MAX_S`, :data:`EYE_DISTANCE_MM`).

Examples
--------
>>> cfg = load_panel_config()
>>> [c.name for c in cfg.controls][:3]
['Start meal', 'Pause', 'Resume']
>>> cfg.control("next").signal_in("X10")
'u7'
>>> cfg.control("stop").signal_in("X3")
'u8'
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from typing import Annotated

from pydantic import Field

from ..config.paths import MODELS_DIR
from ..errors import DataFileError
from ..config.schema import load_data_yaml, load_dataclass
from ..feeding.mouth import MouthOpen

__all__ = ["Control", "Connections", "Screen", "Heartbeat", "SingleSwitch", "MouthOpen", "PanelSettings", "PanelConfig",
           "PANEL_FILE", "load_panel_config", "DETECTOR_SIGNALS", "HEARTBEAT_MAX_S",
           "LONG_PRESS_MAX_S", "EYE_DISTANCE_MM", "MAX_BITES"]

PANEL_FILE = MODELS_DIR / "panel.yaml"

#: Signals that report what the robot itself measured (the net's descriptions): food seen
#: (food_located), positioning complete (u2), grasp confirmed (u3), face visually located
#: (u4), feeding position reached (u5), a search failed (u11).  Only the feeding actions and
#: the supervisor's timeouts post them; a panel control never does.
DETECTOR_SIGNALS = frozenset({"food_located", "u2", "u3", "u4", "u5", "u11"})
#: The longest silence of the controlling client before the heartbeat pauses the arm (s):
#: the control seat's own takeover time (``robobk.panel.control.ControlSeat``, 2 s).
HEARTBEAT_MAX_S = 2.0
#: The longest hold of the single switch that must press Stop (s).
LONG_PRESS_MAX_S = 3.0
#: Interpupillary distances of people from five years old up (mm): Dodgson, "Variation
#: and extrema of human interpupillary distance", Proc. SPIE 5291 (2004): adults 45-80 mm
#: (most 50-75 mm), children down to about 40 mm.
EYE_DISTANCE_MM = (40.0, 80.0)
#: The most portions a bowl may hold for one meal (``settings.max_bites``; ``robobk serve
#: --bites``), the same bound as ``robobk simulate`` and ``robobk run``.
MAX_BITES = 1000


@dataclass(frozen=True)
class Control:
    """One button of the page."""

    id: str
    name: str
    offers: dict[str, str] = field(default_factory=dict)
    #: only the caregiver's deliberate, confirmed press posts it: never the person's switch
    #: (the scan skips it, a long press never reaches it) and never a bare API call (the
    #: request must carry ``"confirm": true``).  Every control that leaves the latched
    #: emergency stop must be one.
    caregiver: bool = False

    def signal_in(self, place: str) -> str | None:
        """The signal this control posts in ``place`` (``None``: not offered there)."""
        return self.offers.get(place, self.offers.get("*"))

    @property
    def signals(self) -> set[str]:
        return set(self.offers.values())


@dataclass(frozen=True)
class Heartbeat:
    """Pause (``signal``) when the controlling client is silent ``timeout_s`` in ``places``."""

    timeout_s: Annotated[float, Field(gt=0, le=HEARTBEAT_MAX_S)] = 1.0
    places: tuple[str, ...] = ("X4", "X5", "X6")
    signal: str = "u10"

    def __post_init__(self):
        if not 0 < self.timeout_s <= HEARTBEAT_MAX_S:
            raise ValueError(f"timeout_s must be within 0..{HEARTBEAT_MAX_S} s, found "
                             f"{self.timeout_s}")


#: The keys a second switch may send (two-switch mode: Space steps, this one selects);
#: none of them moves the focus.
SELECT_KEYS = ("Enter", "Shift", "Control", "Alt")


@dataclass(frozen=True)
class SingleSwitch:
    """Automatic scanning: the highlight moves every ``scan_s``; a long press is Stop.
    Two-switch mode: Space steps the highlight, ``select_key`` chooses it (no timer)."""

    scan_s: float = 1.2
    long_press_s: Annotated[float, Field(gt=0, le=LONG_PRESS_MAX_S)] = 1.0
    select_key: str = "Enter"

    def __post_init__(self):
        if not (self.scan_s > 0 and 0 < self.long_press_s <= LONG_PRESS_MAX_S):
            raise ValueError(f"scan_s must be > 0 and long_press_s within 0..{LONG_PRESS_MAX_S} "
                             f"s, found {self.scan_s}, {self.long_press_s}")
        if self.select_key not in SELECT_KEYS:
            raise ValueError(f"select_key must be one of {', '.join(SELECT_KEYS)}, found "
                             f"{self.select_key!r}")


@dataclass(frozen=True)
class PanelSettings:
    """Limits of what the page lets a caregiver edit beyond the verified envelope's own."""

    max_bites: Annotated[int, Field(ge=1, le=MAX_BITES)] = 10
    #: the person's eye spacing a caregiver may enter (mm), within EYE_DISTANCE_MM
    eye_distance_mm: tuple[float, float] = (45.0, 80.0)

    def __post_init__(self):
        if not 1 <= self.max_bites <= MAX_BITES:
            raise ValueError(f"max_bites must be within 1..{MAX_BITES}, found {self.max_bites}")
        lo, hi = self.eye_distance_mm
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"eye_distance_mm must be [min, max] with 0 < min < max, "
                             f"found [{lo}, {hi}]")


@dataclass(frozen=True)
class Connections:
    """The web server's bound on open connections (:mod:`robobk.panel.gate`)."""

    #: at most this many open at once (and never more than the descriptor limit less
    #: ``reserve_fds``); over it, the oldest HTTP connection is closed for the new one
    max_open: Annotated[int, Field(ge=16, le=4096)] = 256
    #: descriptors kept for the server's own files (the log, the camera, the plant's link)
    reserve_fds: Annotated[int, Field(ge=16, le=1024)] = 64
    #: an HTTP connection must complete a request this soon after opening or its last answer
    slow_client_s: Annotated[float, Field(ge=1.0, le=60.0)] = 10.0

    def __post_init__(self):
        if not (16 <= self.max_open <= 4096 and 16 <= self.reserve_fds <= 1024
                and 1.0 <= self.slow_client_s <= 60.0):
            raise ValueError(f"max_open must be within 16..4096, reserve_fds 16..1024 and "
                             f"slow_client_s 1..60 s, found {self.max_open}, {self.reserve_fds}, "
                             f"{self.slow_client_s}")


@dataclass(frozen=True)
class Screen:
    """What the page says in one place of the net, in the words of a meal."""

    say: str                              # what is happening ("Scooping food")
    next: str = ""                        # what to do next ("Press Stop at any time")
    mouth_open: str | None = None         # instead of ``say`` in a mouth-open meal
    finished: str | None = None           # instead of ``say`` once the meal is over
    moving: str | None = None             # instead of ``say`` while the arm still moves


@dataclass(frozen=True)
class PanelConfig:
    controls: tuple[Control, ...] = ()
    stop_control: str = "stop"
    heartbeat: Heartbeat = field(default_factory=Heartbeat)
    single_switch: SingleSwitch = field(default_factory=SingleSwitch)
    mouth_open: MouthOpen = field(default_factory=MouthOpen)
    settings: PanelSettings = field(default_factory=PanelSettings)
    connections: Connections = field(default_factory=Connections)
    #: "Done eating": place -> the signals posted in turn there (the meal ends, the arm
    #: moves away and parks); the button is offered only in these places
    done_eating: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: place -> what the page says there (a place without one shows its net description)
    screens: dict[str, Screen] = field(default_factory=dict)

    def control(self, cid: str) -> Control:
        for c in self.controls:
            if c.id == cid:
                return c
        raise KeyError(cid)

    @property
    def signals(self) -> set[str]:
        """Every signal a control may post (the only ones the API accepts)."""
        return set().union(*(c.signals for c in self.controls)) if self.controls else set()

    @property
    def caregiver_signals(self) -> set[str]:
        """The signals only a confirmed caregiver's press posts (``caregiver: true``)."""
        return set().union(*(c.signals for c in self.controls if c.caregiver)) or set()

    @property
    def stop_signal(self) -> str:
        return self.control(self.stop_control).offers.get("*") or next(
            iter(self.control(self.stop_control).offers.values()))


def load_panel_config(path=None, net=None, supervisor=None, limits=None) -> PanelConfig:
    """Load ``models/panel.yaml`` (or ``path``); with ``net``, check it against the net.

    ``supervisor`` (a :class:`~robobk.supervisor.SupervisorConfig`) and ``limits`` (the
    :class:`~robobk.safety.SafetyLimits`) give the emergency and pause signals and the
    places P11 judges; ``None``: those of ``models/supervisor.yaml``.

    Raises
    ------
    DataFileError
        Naming the file, the line, what was expected and what was found.
    """
    doc = load_data_yaml(path or PANEL_FILE)
    cfg = load_dataclass(PanelConfig, doc)
    ids = [c.id for c in cfg.controls]
    names = [c.name for c in cfg.controls]
    for i, c in enumerate(cfg.controls):
        if ids.count(c.id) > 1 or names.count(c.name) > 1:
            raise DataFileError(doc.file, _where(doc, ("controls", i)), "unique control ids and names",
                                f"{c.id!r} / {c.name!r} twice")
        if not c.offers:
            raise DataFileError(doc.file, _where(doc, ("controls", i, "offers")),
                                "at least one place: signal", "none")
    lo, hi = cfg.settings.eye_distance_mm
    a, b = EYE_DISTANCE_MM
    if not a <= lo < hi <= b:
        raise DataFileError(doc.file, _where(doc, ("settings", "eye_distance_mm")),
                            f"[min, max] within {a:g}..{b:g} mm (people's interpupillary "
                            "distances, Dodgson 2004)", f"[{lo:g}, {hi:g}]")
    if cfg.stop_control not in ids:
        raise DataFileError(doc.file, _where(doc, ("stop_control",)), f"one of the controls {ids}",
                            repr(cfg.stop_control))
    if net is not None:
        places = set(net.place_names)
        labels = {t.signal for t in net.transitions}
        for i, c in enumerate(cfg.controls):
            for place, sig in c.offers.items():
                if place != "*" and place not in places:
                    raise DataFileError(doc.file, _where(doc, ("controls", i, "offers", place)),
                                        f"a place of net {net.name!r}", repr(place))
                if sig not in labels:
                    raise DataFileError(doc.file, _where(doc, ("controls", i, "offers", place)),
                                        f"a signal of net {net.name!r}", repr(sig))
        for place in cfg.screens:
            if place not in places:
                raise DataFileError(doc.file, _where(doc, ("screens", place)),
                                    f"a place of net {net.name!r}", repr(place))
        for j, place in enumerate(cfg.heartbeat.places):
            if place not in places:
                raise DataFileError(doc.file, _where(doc, ("heartbeat", "places", j)),
                                    f"a place of net {net.name!r}", repr(place))
        if cfg.heartbeat.signal not in labels:
            raise DataFileError(doc.file, _where(doc, ("heartbeat", "signal")),
                                f"a signal of net {net.name!r}", repr(cfg.heartbeat.signal))
        _check_safety(doc, cfg, net, supervisor, limits)
    return cfg


def _where(doc, key) -> str:
    """``line N (a.b.c)``: the line and the key, for the message."""
    dotted = ".".join(map(str, key))
    line = doc.line(key)
    return f"line {line} ({dotted})" if line is not None else f"key {dotted}"


def _check_safety(doc, cfg, net, supervisor, limits) -> None:
    """What the safety case needs of the panel (see the module notes)."""
    if supervisor is None:
        from ..supervisor import load_config
        supervisor = load_config()
    if limits is None:
        from ..safety import load_safety_limits
        limits = load_safety_limits()
    em = supervisor.emergency_label
    for i, c in enumerate(cfg.controls):
        for place, sig in c.offers.items():
            if sig in DETECTOR_SIGNALS:
                raise DataFileError(doc.file, _where(doc, ("controls", i, "offers", place)),
                                    "a signal a person may post (not one of the detectors' "
                                    + ", ".join(sorted(DETECTOR_SIGNALS)) + ")", repr(sig))
    si = [c.id for c in cfg.controls].index(cfg.stop_control)
    stop = cfg.controls[si]
    for place, sig in stop.offers.items():
        if sig != em:
            raise DataFileError(doc.file, _where(doc, ("controls", si, "offers", place)),
                                f"the emergency signal {em!r} (the Stop control stops)", repr(sig))
    if "*" not in stop.offers:
        raise DataFileError(doc.file, _where(doc, ("controls", si, "offers")),
                            f'"*": {em} (Stop wherever the net enables it)',
                            "offers in " + ", ".join(sorted(stop.offers)) + " only")
    # the latched stop: where the emergency signal leads; only a caregiver leaves it
    latched = {p for t in net.transitions_labelled(em) for p, _ in t.outputs}
    places, labels = set(net.place_names), {t.signal for t in net.transitions}
    for place, sigs in cfg.done_eating.items():
        for sig in sigs:
            if place not in places or sig not in labels or sig in DETECTOR_SIGNALS:
                raise DataFileError(doc.file, _where(doc, ("done_eating", place)),
                                    f"places and signals of net {net.name!r}, none a "
                                    "detector's", f"{place!r}: {list(sigs)}")
        if place in latched:
            raise DataFileError(doc.file, _where(doc, ("done_eating", place)),
                                "no place of the latched stop (only a caregiver leaves it)",
                                repr(place))
    for i, c in enumerate(cfg.controls):
        if c.id == cfg.stop_control or c.caregiver:
            continue
        for place in sorted(latched):
            if c.signal_in(place) is not None:
                key = place if place in c.offers else "*"
                raise DataFileError(doc.file, _where(doc, ("controls", i, "offers", key)),
                                    f"caregiver: true on a control offered in {place} (the "
                                    "latched emergency stop: only a caregiver's confirmed press "
                                    "releases it, never the person's switch)",
                                    f"control {c.id!r} without it")
    hb = cfg.heartbeat
    missing = [p for p in limits.level_places if p not in hb.places]
    if missing:
        raise DataFileError(doc.file, _where(doc, ("heartbeat", "places")),
                            "at least the places the spoon is near the face (safety.level_places: "
                            + ", ".join(limits.level_places) + ")",
                            "a list without " + ", ".join(missing))
    pause = supervisor.event_signals.get("pause_requested")
    allowed = [s for s in (pause, em) if s]
    if hb.signal not in allowed:
        raise DataFileError(doc.file, _where(doc, ("heartbeat", "signal")),
                            "the pause or the emergency signal (" + " or ".join(allowed) + ")",
                            repr(hb.signal))
    for j, place in enumerate(hb.places):
        if not any(p == place for t in net.transitions_labelled(hb.signal) for p, _ in t.inputs):
            raise DataFileError(doc.file, _where(doc, ("heartbeat", "places", j)),
                                f"a place where the net enables {hb.signal!r}", repr(place))
