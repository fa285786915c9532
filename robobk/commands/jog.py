"""``robobk jog --port PORT|sim``: manual mode — move the arm joint by joint, teach poses.

The arm is homed first (the hardware file doctor wrote is required on a real port), then
one command per line from the terminal (or ``--script FILE``):

``J1 +5`` / ``J3 -2.5``   turn one joint by that many degrees;
``go NAME``               move to a named pose of models/poses.yaml;
``where``                 print the joint angles the arm reports;
``teach NAME``            store the reported pose as NAME (``joints_deg``) in ``--teach FILE``;
``quit``                  end (so does the end of the input).

Every move stays within the meal's limits: the joint limits of models/arm.yaml, at most
``--speed-scale`` of the joints' speed (0.05..0.5, default 0.25), and, checked with the
model's scene before it starts, the scenario's collision clearance from the arm itself, the
table, the bowl and the person along the whole move; a move beyond them is refused (one
line saying why) and nothing moves.  An e-stop, a limit or any fault ends the session
(exit 1).  ``--teach FILE`` starts as a copy of the pose file (or FILE itself when it
exists); each taught pose is written only after the whole file loads as a pose file.

Exit status: 0 the input ended; 1 the arm reported a fault; 2 bad input before the port.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path


__all__ = ["register", "run", "JogSession"]


def register(subparsers) -> None:
    from ..argtypes import number

    p = subparsers.add_parser("jog", help="manual mode: jog joints, go to named poses, teach "
                                          "poses (within the meal's limits)",
                              description=__doc__.split("\n\n")[1])
    p.add_argument("--port", required=True, help="serial port, or 'sim' (the firmware in simavr)")
    p.add_argument("--hardware", metavar="FILE", default=None,
                   help="the hardware file robobk doctor wrote (required on a real port)")
    p.add_argument("--script", metavar="FILE", default=None,
                   help="commands, one a line (default: the terminal)")
    p.add_argument("--teach", metavar="FILE", default=None,
                   help="the pose file taught poses go to (created from models/poses.yaml)")
    p.add_argument("--speed-scale", type=number(0.05, 0.5), default=0.25, metavar="F",
                   help="fraction of the joints' speed and acceleration (0.05..0.5; default 0.25)")
    p.set_defaults(func=run)


class JogSession:
    """The commands on a plant (any :class:`~robobk.plants.Plant`); ``clear(start, goal)``
    raises :class:`~robobk.errors.RobobkError` when a move would come too close to
    something (the command passes the model scene's check)."""

    def __init__(self, plant, arm, poses, clear, speed_scale=0.25, teach=None, out=None):
        self.plant, self.arm, self.poses, self.clear = plant, arm, poses, clear
        # the stdout of when the session runs, not of when this module was imported
        self.speed_scale, self.teach, self.out = speed_scale, teach, out or sys.stdout

    def say(self, text) -> None:
        print(text, file=self.out, flush=True)

    def q(self) -> np.ndarray:
        import numpy as np
        return np.asarray(self.plant.joint_state().q, dtype=float)

    def run(self, lines) -> int:
        for n, raw in enumerate(lines, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            if line == "quit":
                break
            self.command(line, n)
        return 0

    def command(self, line: str, n: int = 0) -> None:
        import numpy as np
        from ..errors import PlantFault, RobobkError

        words = line.split()
        try:
            if len(words) == 2 and words[0].upper() in ("J1", "J2", "J3", "J4"):
                j = int(words[0][1]) - 1
                deg = _degrees(words[1])
                goal = self.q()
                goal[j] += math.radians(deg)
                self.move(goal, f"{words[0].upper()} {deg:+g} deg")
            elif len(words) == 2 and words[0] == "go":
                if words[1] not in self.poses:
                    raise RobobkError(f"expected a named pose ({', '.join(sorted(self.poses))}), "
                                      f"found {words[1]!r}")
                self.move(np.asarray(self.poses[words[1]], dtype=float), f"go {words[1]}")
            elif words == ["where"]:
                self.say("at " + _fmt(self.q()))
            elif len(words) == 2 and words[0] == "teach":
                self.learn(words[1])
            else:
                raise RobobkError("expected J1..J4 ±DEG, go NAME, where, teach NAME or quit, "
                                  f"found {line!r}")
        except PlantFault:
            raise
        except RobobkError as exc:
            self.say(f"refused (line {n}): {exc}; nothing moved")

    def move(self, goal, what) -> None:
        import numpy as np
        from ..errors import RobobkError
        from ..motion import trapezoid
        from ..vision.capture import _wait_move

        lo, hi = np.asarray(self.arm.lower), np.asarray(self.arm.upper)
        bad = np.flatnonzero((goal < lo - 1e-9) | (goal > hi + 1e-9))
        if len(bad):
            j = int(bad[0])
            raise RobobkError(f"{what}: expected J{j + 1} within {math.degrees(lo[j]):g}.."
                              f"{math.degrees(hi[j]):g} deg (models/arm.yaml), found "
                              f"{math.degrees(goal[j]):.1f} deg")
        start = self.q()
        self.clear(start, goal)
        _wait_move(self.plant, self.plant.move(trapezoid(start, goal, self.arm,
                                                         scale=self.speed_scale), tag="jog"), 60.0)
        self.say(f"{what}: at {_fmt(self.q())}")

    def learn(self, name: str) -> None:
        import numpy as np
        from ..errors import RobobkError

        if self.teach is None:
            raise RobobkError("teach: expected --teach FILE (where taught poses go), found none")
        if not name.replace("_", "").isalnum():
            raise RobobkError(f"teach: expected a pose name of letters, digits and _, found {name!r}")
        write_taught_pose(self.teach, name, np.degrees(self.q()))
        self.poses[name] = self.q()
        self.say(f"taught {name}: {_fmt(self.q())} → {self.teach}")


def _degrees(text: str) -> float:
    from ..argtypes import number
    from ..errors import RobobkError

    try:
        return number(-360.0, 360.0)(text)
    except Exception:
        raise RobobkError(f"expected a jog in degrees within -360..360, found {text!r}") from None


def _fmt(q) -> str:
    return "[" + ", ".join(f"{math.degrees(x):.2f}" for x in q) + "] deg"


def write_taught_pose(path, name: str, joints_deg) -> None:
    """Add (or replace) pose ``name`` as ``joints_deg`` in the pose file ``path`` (a copy of
    models/poses.yaml when it does not exist yet); written only once the new file loads."""
    import os
    import tempfile

    import yaml

    from ..config.poses import load_poses
    from ..config.scenario import default_scenario

    sc = default_scenario()
    p = Path(path)
    src = p if p.exists() else sc.path("poses")
    doc = yaml.safe_load(Path(src).read_text(encoding="utf-8"))
    doc["poses"][name] = {"joints_deg": [round(float(x), 3) for x in joints_deg]}
    text = ("# robobk jog --teach: the pose file with the taught poses (joint angles, degrees)\n"
            + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None))
    fd, tmp = tempfile.mkstemp(dir=p.parent if str(p.parent) else ".", suffix=".yaml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        load_poses(tmp, sc)                    # the whole file must load: limits, IK, names
        os.replace(tmp, p)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def run(args) -> int:
    import numpy as np
    from ..config.options import load_options
    from ..config.poses import load_poses
    from ..config.scenario import default_scenario
    from ..errors import PlantFault, RobobkError
    from ..kinematics import default_arm
    from ..plants.serial import SerialPlant
    from .calibrate import _check_clearance

    real = args.port != "sim"
    sc, arm = default_scenario(), default_arm()
    poses = load_poses(scenario=sc)
    opts = load_options(args.hardware, None if real else poses["home"], measured=real)
    if args.teach is not None:
        t = Path(args.teach)
        if t.is_dir() or not t.parent.is_dir():
            raise RobobkError(f"--teach {t}: expected a file in an existing directory")
    if args.script is not None:
        from petri.limits import read_bounded

        lines = read_bounded(args.script, "a jog script", 64 * 1024).decode("utf-8", "replace")
        lines = lines.splitlines()
    else:
        lines = sys.stdin
    plant = SerialPlant(args.port, arm=arm, options=opts, require_stored_home=real)
    try:
        session = JogSession(plant, arm, dict(poses), lambda a, b: _check_clearance([b], a, arm, sc)
                             if not np.allclose(a, b) else None, args.speed_scale, args.teach)
        session.say(f"robobk jog --port {args.port}: homed, at {_fmt(session.q())}")
        try:
            return session.run(lines)
        except PlantFault as exc:
            print(f"robobk jog: {exc}", file=sys.stderr)
            return 1
    finally:
        plant.close()
