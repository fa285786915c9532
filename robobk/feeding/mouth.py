""""Open your mouth for the next bite": the approach waits for the person's open mouth.

ADA's bite initiation, as an option of every meal (``robobk simulate --mouth-open``,
``robobk serve --mouth-open``).  The face search (X4) still centres the face, but offers
its signal (``u4``: the approach starts) only once the mouth-open ratio (inner-lip gap
over mouth width, measured by vision's face mesh on the camera's pixels) has stayed above
vision's open threshold (``face.mouth_open_ratio`` of ``models/vision.yaml``) for
``hold_s``; X4's timeout is raised to ``wait_s`` meanwhile.  At the stand-off (X6) the
bite counts as taken when the mouth closes on the spoon: seen open there and then at or
below ``closed_ratio`` for ``closed_hold_s``, or when the spoon's load cell says so (the
load falls at the mouth: :class:`robobk.feeding.load.HoldForBite`; without a cell, the
plant's ``bite_taken``, a button on the arm), or when the person says so (the panel's Next
bite).  The thresholds and times are data:
``models/panel.yaml``, key ``mouth_open`` (:class:`MouthOpen`).

The ratio comes from the meal's perception: vision's face mesh on the frame's pixels
(:func:`mouth_open_ratio`, :class:`robobk.vision.Vision`), or, when the meal was given the
simulated sensor (:class:`robobk.sim.perception.SimulatedPerception`, ``--no-camera``), that
sensor's reading.  A frame without an image gives no ratio (never the simulator's truth): no
mouth seen is ``None``, and the approach waits.

Examples
--------
>>> from robobk.plants import CameraFrame
>>> mouth_open_ratio(CameraFrame(0.0, None, {"mouth_open_ratio": 0.5})) is None
True
>>> mouth_open_ratio(None) is None
True
>>> load_mouth_params().hold_s
1.0
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, replace

from ..config.paths import MODELS_DIR
from ..supervisor.core import Action

__all__ = ["MouthOpen", "MouthGate", "load_mouth_params", "mouth_open_ratio", "open_threshold",
           "mouth_actions", "mouth_plan", "MOUTH_FILE"]

#: where the option's thresholds live (key ``mouth_open``)
MOUTH_FILE = MODELS_DIR / "panel.yaml"


@dataclass(frozen=True)
class MouthOpen:
    """Bite initiation by opening the mouth: when it counts as closed, and the hold times.

    Open is vision's own threshold (``face.mouth_open_ratio`` of ``models/vision.yaml``).
    """

    closed_ratio: float = 0.08
    hold_s: float = 1.0
    closed_hold_s: float = 0.5
    wait_s: float = 60.0

    def __post_init__(self):
        if not self.closed_ratio >= 0:
            raise ValueError(f"closed_ratio must be >= 0, found {self.closed_ratio}")
        if self.hold_s < 0 or self.closed_hold_s < 0:
            raise ValueError("hold_s and closed_hold_s must be >= 0")
        if not self.wait_s > 0:
            raise ValueError(f"wait_s must be > 0, found {self.wait_s}")


def load_mouth_params(path=None) -> MouthOpen:
    """The ``mouth_open`` section of ``models/panel.yaml`` (or ``path``)."""
    from ..config.schema import load_dataclass

    return load_dataclass(MouthOpen, path or MOUTH_FILE, ("mouth_open",))


_VISION = {}
_LOCK = threading.Lock()


def vision():
    """A :class:`robobk.vision.Vision` of this process's own (built on first use)."""
    with _LOCK:
        if "v" not in _VISION:
            from ..vision.pipeline import Vision
            _VISION["v"] = Vision()
        return _VISION["v"]


def open_threshold() -> float:
    """Vision's open-mouth threshold (``face.mouth_open_ratio``, models/vision.yaml)."""
    from ..vision.params import load_vision_params

    return load_vision_params().face.mouth_open_ratio


def mouth_open_ratio(frame, faces=None) -> float | None:
    """The mouth's inner-lip gap / width in ``frame``, or ``None`` when no mouth is measured.

    ``faces``: the detections already made on ``frame`` (else this process's own vision runs).
    """
    if frame is None:
        return None
    if getattr(frame, "image", None) is not None:
        if faces is None:
            v = vision()
            with _LOCK:
                faces = v.faces(frame)
        return None if not faces or faces[0].mouth_ratio is None else float(faces[0].mouth_ratio)
    return None                  # no pixels, no mouth: the simulator's truth never stands in


class _Ctx:
    """An action context whose ``emit`` of the gated signal is held back."""

    def __init__(self, ctx, gate):
        self._ctx, self._gate = ctx, gate

    def __getattr__(self, name):
        return getattr(self._ctx, name)

    def emit(self, signal, **data):
        if signal == self._gate.held_signal:
            self._gate.ready = dict(data)
        else:
            self._ctx.emit(signal, **data)


class MouthGate(Action):
    """Wrap an action: its ``held_signal`` waits for the mouth (see the module notes)."""

    def __init__(self, inner: Action, meal, cfg: MouthOpen, held_signal: str, want: str):
        self.inner, self.meal, self.cfg = inner, meal, cfg
        self.open_ratio = open_threshold()
        self.held_signal, self.want = held_signal, want
        self.ready = None if want == "open" else {}
        self._since = None
        self._seen_open = False

    def start(self, ctx):
        self._wrapped = _Ctx(ctx, self)
        self.inner.start(self._wrapped)

    def on_plant_event(self, ctx, ev):
        self.inner.on_plant_event(self._wrapped, ev)

    def cancel(self, ctx):
        self.inner.cancel(self._wrapped)

    def tick(self, ctx):
        self.inner.tick(self._wrapped)
        if self.ready is None:
            return
        frame = ctx.plant.camera_frame()
        perception = getattr(self.meal, "perception", None)
        own = getattr(perception, "mouth_open_ratio", None)   # the simulated sensor's reading
        if own is not None:
            r = own(frame)
        else:
            seen = getattr(perception, "vision", None)
            faces = seen.faces(frame) if seen is not None and frame is not None \
                and frame.image is not None else None      # the actions' own detections
            r = mouth_open_ratio(frame, faces)
        c = self.cfg
        if self.want == "open":
            ok, hold = r is not None and r > self.open_ratio, c.hold_s
        else:
            if r is not None and r > self.open_ratio:
                self._seen_open = True
            ok, hold = self._seen_open and r is not None and r <= c.closed_ratio, c.closed_hold_s
        if not ok:
            self._since = None
            return
        if self._since is None:
            self._since = ctx.now()
        if ctx.now() - self._since >= hold - 1e-9:
            self._fire(ctx, {**self.ready, "mouth_open_ratio": round(r, 3), "mouth": self.want},
                       count=self.want == "closed")

    def _fire(self, ctx, data, count):
        self.ready = None
        if count:
            self.meal.bites_delivered += 1
            self.meal.bite_times.append(ctx.now())
            data["bite"] = self.meal.bites_delivered
        ctx.emit(self.held_signal, **data)


class _Counted(_Ctx):
    """The hold's own ``u6`` (it counted the bite: the load fell at the mouth, the spoon came
    empty, or a button without a cell) passes at once and disarms the gate."""

    def emit(self, signal, **data):
        if signal == self._gate.held_signal:
            self._gate.ready = None
        self._ctx.emit(signal, **data)


class _BiteGate(MouthGate):
    """The stand-off hold of the open-mouth meal: the bite counts when the camera sees the
    mouth close on the spoon, or when the load cell's hold says so
    (:class:`robobk.feeding.load.HoldForBite`); the simulated person's ``bite_taken`` never
    decides where a cell is fitted."""

    def __init__(self, meal, cfg):
        from .load import HoldForBite

        super().__init__(HoldForBite(meal), meal, cfg, "u6", "closed")

    def start(self, ctx):
        self._wrapped = _Counted(ctx, self)
        self.inner.start(self._wrapped)


def check_thresholds(cfg: MouthOpen, source=None) -> None:
    """``closed_ratio`` must lie below vision's open threshold (else nothing ever counts)."""
    if cfg.closed_ratio < open_threshold():
        return
    from ..errors import DataFileError
    raise DataFileError(str(source or "models/panel.yaml"), "key mouth_open.closed_ratio",
                        f"less than vision's open threshold {open_threshold():g} "
                        f"(models/vision.yaml face.mouth_open_ratio)", f"{cfg.closed_ratio:g}")


def mouth_actions(actions: dict, meal, cfg: MouthOpen | None = None) -> dict:
    """``actions`` plus ``search_face_mouth`` and ``hold_for_bite_mouth`` (see the module notes)."""
    cfg = cfg or load_mouth_params()
    check_thresholds(cfg)
    face = actions["search_face"]
    out = dict(actions)
    out["search_face_mouth"] = lambda: MouthGate(face(), meal, cfg, "u4", "open")
    out["hold_for_bite_mouth"] = lambda: _BiteGate(meal, cfg)
    return out


def mouth_plan(plan, cfg: MouthOpen):
    """``plan`` (a :class:`robobk.meal.MealPlan`) with the places bound to ``search_face``
    and ``hold_for_bite`` bound to their open-mouth actions and the face search's timeout
    raised to ``wait_s``; the thresholds are checked first (bad data, nothing moves)."""
    from ..supervisor import TimeoutSpec

    check_thresholds(cfg)
    config = plan.config
    bindings, timeouts = dict(config.bindings), dict(config.timeouts)
    for pl in plan.net.places:
        if pl.action in ("search_face", "hold_for_bite"):
            bindings[pl.name] = f"{pl.action}_mouth"
        if pl.action == "search_face":
            spec = timeouts.get(pl.name) or (
                TimeoutSpec(pl.timeout.seconds, pl.timeout.signal) if pl.timeout else None)
            if spec is not None:
                timeouts[pl.name] = TimeoutSpec(max(cfg.wait_s, spec.seconds), spec.signal)
    return replace(plan, config=replace(config, bindings=bindings, timeouts=timeouts))
