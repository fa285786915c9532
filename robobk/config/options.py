"""SerialPlant options (``--hardware FILE``) and the simulated limit switches' geometry.

>>> opts = load_options(None)
>>> opts.sim_limit_at is None or isinstance(opts.sim_limit_at, tuple)
True
"""

from __future__ import annotations

__all__ = ["load_options", "simulated_switches", "park_problem", "SWITCH_MARGIN_DEG",
           "SIM_FIXED_KEYS", "MEASURED_KEYS"]

SWITCH_MARGIN_DEG = 40.0   # simulated switches sit this far beyond the lower joint limits
#: keys the simulated arm's switches fix (``--port sim``): a hardware file that sets one is
#: refused there rather than silently overridden
SIM_FIXED_KEYS = ("home_steps", "homing_speed", "sim_limit_at")


def park_problem(park_steps, arm=None):
    """``(axis, expected, found)`` when ``park_steps`` (absolute motor steps) is not a pose
    within the arm's joint limits, converted with its steps per revolution and the J2→J3
    coupling; ``None`` when it is (or there is no park pose)."""
    import math

    import numpy as np

    from ..kinematics import default_arm
    from ..motion import steps_to_angles

    if park_steps is None:
        return None
    arm = arm or default_arm()
    q = steps_to_angles(np.asarray(park_steps, dtype=float), arm)
    # one motor step of rounding either way
    tol = 2 * math.pi / np.asarray(arm.steps_per_rev, dtype=float) * (1 + abs(arm.coupling[2]))
    for i in range(len(q)):
        if not (arm.lower[i] - tol[i] <= q[i] <= arm.upper[i] + tol[i]):
            return (i, f"a pose within the arm's joint limits (J{i + 1} "
                       f"{math.degrees(arm.lower[i]):g}..{math.degrees(arm.upper[i]):g} deg, "
                       f"models/arm.yaml)",
                    f"J{i + 1} at {math.degrees(q[i]):.1f} deg ({int(park_steps[i])} steps)")
    return None


#: keys a hardware file for a real arm must set itself (``robobk run --port P``): what
#: ``robobk doctor`` measured on that arm, never a default
MEASURED_KEYS = ("home_steps", "park_steps")


def load_options(path, sim_home_q=None, arm=None, measured: bool = False):
    """SerialPlant options from ``path`` (YAML; the defaults when ``None``).

    With ``measured`` (a run on a real arm) the file must exist and set every key of
    :data:`MEASURED_KEYS` (the home positions doctor measured, and the pose to park in):
    the defaults would home the arm to positions nobody measured.

    With ``sim_home_q`` (the pose the simulated arm powers up in) the simulated limit
    switches are placed as :func:`simulated_switches` says; a file that sets one of
    :data:`SIM_FIXED_KEYS` to another value than the simulated arm's is refused there
    (never silently replaced), and its ``park_steps`` (if any) are used instead of the home
    pose.  ``park_steps`` must be a pose within the joint limits
    (:func:`park_problem`) on every path, and ``home_on_start`` true (the firmware moves
    only homed joints, and the park pose is reached right after homing).

    Raises
    ------
    DataFileError
        Naming the file, the line and the key.
    """
    from ..errors import DataFileError, RobobkError
    from ..plants.serial import SerialPlantOptions
    from .schema import load_data_yaml, load_dataclass

    given = {}
    if measured and not path:
        raise RobobkError(
            "--hardware: expected the hardware file robobk doctor --port PORT wrote for this arm "
            "(hardware.yaml: the home positions it measured and stored in the board's EEPROM), "
            "found none; a real arm is never homed with default positions")
    if path:
        doc = load_data_yaml(path)
        opts = load_dataclass(SerialPlantOptions, doc)

        def fail(key, expected, found):
            keys = ".".join(str(k) for k in key)
            raise DataFileError(doc.file, f"line {doc.line(key)} ({keys})", expected, found)

        bad = opts.problem()
        if bad is not None:
            fail(*bad)
        if not opts.home_on_start:
            fail(("home_on_start",), "true (the firmware moves only homed joints: a run homes "
                 "first)", "false")
        given = doc.data if isinstance(doc.data, dict) else {}
        if sim_home_q is not None:
            fixed = simulated_switches(opts, sim_home_q, arm)
            for key in SIM_FIXED_KEYS:
                mine, theirs = getattr(opts, key), getattr(fixed, key)
                if key in given and tuple(mine) != tuple(theirs):
                    fail((key,), f"with --port sim, no {key} or the simulated arm's own "
                         f"{list(theirs)} (its switches fix {', '.join(SIM_FIXED_KEYS)}; "
                         "park_steps and the other keys are used)", str(list(mine)))
        bad = park_problem(opts.park_steps, arm)
        if bad is not None:
            fail(("park_steps", bad[0]), bad[1], bad[2])
        for key in MEASURED_KEYS if measured else ():
            if given.get(key) is None:
                raise DataFileError(doc.file, None, f"{key} (measured by robobk doctor --port "
                                    "PORT, which writes this file) for a run on a real arm",
                                    "none" if key not in given else "null")
    else:
        opts = SerialPlantOptions()
    if sim_home_q is None:
        return opts
    sim = simulated_switches(opts, sim_home_q, arm)
    if given.get("park_steps") is not None:
        from dataclasses import replace
        sim = replace(sim, park_steps=opts.park_steps)
    return sim


def simulated_switches(opts, sim_home_q, arm=None):
    """``opts`` with the simulated arm's limit switches and homing (``--port sim``).

    The switches sit ``SWITCH_MARGIN_DEG`` beyond the lower joint limits (in motor angle)
    from ``sim_home_q``, the pose the simulated arm powers up in, and ``home_steps`` is the
    motor position where they open, so the firmware's step counts are the DH motor steps.
    """
    from dataclasses import replace

    import numpy as np

    from ..kinematics import default_arm
    from ..motion import angles_to_steps

    arm = arm or default_arm()
    home_m = angles_to_steps(sim_home_q, arm)
    lower = np.asarray(arm.lower) - np.radians(SWITCH_MARGIN_DEG)
    sw = angles_to_steps(lower, arm)
    sw[2] = min(sw[2], angles_to_steps([0, arm.lower[1], lower[2], 0], arm)[2])
    limit_at = tuple(int(sw[i] - home_m[i]) for i in range(3))
    home_steps = tuple(int(sw[i] + 1) for i in range(3)) + (int(home_m[3]),)
    return replace(opts, sim_limit_at=limit_at, home_steps=home_steps,
                   homing_speed=(2000, 2000, 2000, 0),
                   park_steps=tuple(int(x) for x in home_m))
