"""Meal settings a caregiver may change from the page, only inside the verified envelope.

The limits are read from the same data the verification and the governor use:

- ``bites``: 1 to ``settings.max_bites`` (``models/panel.yaml``: the bowl's portions);
- ``approach_speed_mm_s`` (the straight approach's ``feeding.linear_speed_mm_s``): above 0
  and at most the near-face governor's speed (``feeding.near_face_speed_mps`` of
  ``models/supervisor.yaml``, below P12's ``safety.max_speed_near_face_mps``);
- ``stand_off_mm``: beyond P12's keep-out sphere (``safety.keepout_m``) plus the spoon
  bowl's reach from its centre (the tool's collision box in the URDF) plus the head's
  motion towards the waiting spoon (``feeding.head_motion_mm``) plus the placed mouth's
  error bound (``feeding.placement_error_mm``), and within the person's
  bite reach (``bite_reach_m`` of the person script);
- ``eye_distance_mm``: the person's own distance between the eye centres (close to a
  spectacle prescription's pupillary distance), within ``settings.eye_distance_mm`` of
  ``models/panel.yaml``. The camera's distance to the face is estimated from it, so the
  nominal 63 mm (``face.eye_distance_m`` of ``models/vision.yaml``) places the mouth of a
  person whose eyes are 54 mm apart about 17 % too far: the spoon would stop that much
  deeper (docs/vision.md). Only a meal whose vision reads pixels has it; elsewhere it is
  reported as ``None`` and refused.

A value outside is refused with the reason; nothing is changed unless every value passes.
Settings change only while the arm waits (``EDITABLE_IN``).

Examples
--------
>>> from robobk.panel.assembly import assemble
>>> from robobk.panel.config import load_panel_config
>>> asm = assemble(plant="ideal", bites=2)
>>> apply_settings(asm, load_panel_config(), "X0", {"stand_off_mm": 40.0})[1][:45]
'stand_off_mm 40 refused: expected more than 6'
>>> apply_settings(asm, load_panel_config(), "X0", {"bites": 4})
(True, {'bites': 4, 'approach_speed_mm_s': 30.0, 'stand_off_mm': 67.0, 'eye_distance_mm': None})
"""

from __future__ import annotations

import math
from dataclasses import replace

__all__ = ["envelope", "apply_settings", "current_settings", "EDITABLE_IN"]

EDITABLE_IN = ("X0", "X9", "X10")


def envelope(asm, panel_cfg) -> dict:
    """Each setting's ``min``/``max`` (inclusive unless ``min_exclusive``) and where it comes from."""
    lim, meal = asm.limits, asm.meal
    gov = asm.params.near_face_speed_mps * 1000.0
    reach_person = getattr(asm.person, "bite_reach_m", None)
    head = meal.scenario.feeding.head_motion_mm
    placed = meal.params.placement_error_mm
    eye_lo, eye_hi = panel_cfg.settings.eye_distance_mm
    return {
        "bites": {"min": 1, "max": panel_cfg.settings.max_bites, "step": 1,
                  "why": "1 to the bowl's portions (models/panel.yaml settings.max_bites)"},
        "approach_speed_mm_s": {
            "min": 0.0, "min_exclusive": True, "max": round(gov, 3), "step": 1,
            "why": (f"at most the near-face governor's {gov:g} mm/s (models/supervisor.yaml "
                    f"feeding.near_face_speed_mps; P12 allows {lim.max_speed_near_face_mps * 1000:g})")},
        "stand_off_mm": {
            "min": round((lim.keepout_m + meal.spoon_reach_m) * 1000.0 + head + placed, 1),
            "min_exclusive": True,
            "max": None if reach_person is None else round(reach_person * 1000.0, 1), "step": 1,
            "why": (f"beyond P12's keep-out ({lim.keepout_m * 1000:g} mm) plus the bowl's reach "
                    f"({meal.spoon_reach_m * 1000:.1f} mm) plus the head's motion ({head:g} mm, "
                    f"feeding.head_motion_mm) plus the placed mouth's error ({placed:g} mm, "
                    f"feeding.placement_error_mm), within the person's bite reach"
                    + ("" if reach_person is None else f" ({reach_person * 1000:g} mm)"))},
        "eye_distance_mm": {
            "min": eye_lo, "max": eye_hi, "step": 0.5,
            "why": (f"the person's own distance between the eye centres, {eye_lo:g} to "
                    f"{eye_hi:g} mm (models/panel.yaml settings.eye_distance_mm): the face's "
                    "distance is estimated from it")},
    }


def _vision(asm):
    """The pixel pipeline the meal's perception runs (a scorer may wrap it), or None."""
    p = asm.meal.perception
    p = getattr(p, "inner", p)
    return getattr(p, "vision", None)


def current_settings(asm) -> dict:
    f = asm.meal.scenario.feeding
    vision = _vision(asm)
    return {"bites": asm.meal.bites, "approach_speed_mm_s": f.linear_speed_mm_s,
            "stand_off_mm": f.stand_off_mm,
            "eye_distance_mm": None if vision is None else round(vision.eye_distance_m * 1000, 2)}


def _check(name, value, spec) -> str | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return f"{name}: expected a number, found {value!r}"
    if name == "bites" and int(value) != value:
        return f"bites: expected a whole number, found {value!r}"
    lo, hi, why = spec["min"], spec["max"], spec["why"]
    if spec.get("min_exclusive") and value <= lo:
        return f"{name} {value:g} refused: expected more than {lo:g} — {why}"
    if not spec.get("min_exclusive") and value < lo:
        return f"{name} {value:g} refused: expected at least {lo:g} — {why}"
    if hi is not None and value > hi:
        return f"{name} {value:g} refused: expected at most {hi:g} — {why}"
    return None


def apply_settings(asm, panel_cfg, place: str, values: dict) -> tuple[bool, str | dict]:
    """Check ``values`` against :func:`envelope` and apply them all, or none.

    Returns ``(True, current settings)`` or ``(False, reason)``.
    """
    if place not in EDITABLE_IN:
        return False, (f"settings refused: they change only while the arm waits "
                       f"({', '.join(EDITABLE_IN)}); it is in {place}")
    env = envelope(asm, panel_cfg)
    unknown = sorted(set(values) - set(env))
    if unknown:
        return False, f"settings refused: expected keys among {', '.join(env)}, found {', '.join(unknown)}"
    for name, value in values.items():
        why = _check(name, value, env[name])
        if why is not None:
            return False, why
    vision = _vision(asm)
    if "eye_distance_mm" in values and vision is None:
        return False, ("eye_distance_mm refused: expected a meal whose vision reads the camera's "
                       "pixels, found one on the simulated sensor")
    meal = asm.meal
    fe = {}
    if "approach_speed_mm_s" in values:
        fe["linear_speed_mm_s"] = float(values["approach_speed_mm_s"])
    if "stand_off_mm" in values:
        fe["stand_off_mm"] = float(values["stand_off_mm"])
    if fe:
        from ..errors import DataFileError
        from ..meal import check_stand_off

        scenario = replace(meal.scenario, feeding=replace(meal.scenario.feeding, **fe))
        try:                       # the very check every meal passes before it runs
            check_stand_off(scenario, asm.limits, meal.spoon_reach_m,
                            placement_error_mm=meal.params.placement_error_mm)
        except DataFileError as exc:
            return False, f"stand_off_mm {scenario.feeding.stand_off_mm:g} refused: expected {exc.expected}"
        meal.scenario = scenario
    if "bites" in values:
        meal.bites = int(values["bites"])
    if "eye_distance_mm" in values:
        vision.set_eye_distance(float(values["eye_distance_mm"]) / 1000.0)
    return True, current_settings(asm)
