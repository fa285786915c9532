"""``robobk doctor --port PORT|sim``: bring-up checks of the arm, and its hardware file.

Checks the firmware's version and protocol hash, the EEPROM configuration, the e-stop
circuit and the motor-power contactor, each limit switch, the hold and resume buttons, the
spoon's load cell (tare with the spoon empty, scale with a ``--load-mass`` calibration mass), the
steps per radian of every joint against the arm file, and measures ``home_steps`` by a
guided homing; then writes the hardware file for ``robobk run --hardware FILE`` and stores
the home positions in the firmware's EEPROM.  Each step asks the maker to act (press the
e-stop, a switch...) and to press Enter, or answers from ``--answers FILE`` (one line per
prompt); with ``--port sim`` the doctor acts on the simulated arm itself.

Exit status: 0 every check passed (the hardware file is written), 1 a check failed, 2 bad
input (a missing or busy port, a bad file).  See docs/firmware.md.
"""

from __future__ import annotations

import json
import sys

#: the largest ``--answers`` file read (bytes): a few hundred prompts' worth of lines
MAX_ANSWERS_BYTES = 64 * 1024


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "doctor", help="bring-up checks of the arm and its firmware; writes the hardware file",
        description=__doc__.split("\n\n")[1])
    p.add_argument("--port", required=True,
                   help="serial port or pyserial URL, or 'sim' for the firmware in simavr")
    p.add_argument("--hardware", metavar="FILE", default=None,
                   help="SerialPlant options to start from (homing speeds; YAML)")
    p.add_argument("--write", metavar="FILE", default="hardware.yaml",
                   help="where to write the hardware file (default hardware.yaml)")
    p.add_argument("--answers", metavar="FILE", default=None,
                   help="answers to the prompts, one line each (default: the terminal)")
    p.add_argument("--load-mass", metavar="G", type=float, default=100.0,
                   help="the load cell's calibration mass in grams (default 100; 10..400)")
    p.add_argument("--json", action="store_true", help="print the report as one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    import yaml

    from ..config.options import load_options
    from ..config.paths import check_writable
    from ..config.poses import load_poses
    from ..config.scenario import default_scenario
    from ..errors import RobobkError
    from ..hardware.doctor import SimMaker, TerminalMaker, run_doctor
    from ..hardware.link import Link
    from ..kinematics import default_arm

    # every file is read and checked before the port is opened
    out = Path(args.write)
    if out.is_dir() or not out.parent.is_dir():
        raise RobobkError(f"--write {out}: expected a file in an existing directory, found "
                          + ("a directory" if out.is_dir() else "no such directory"))
    check_writable(out, "--write")
    if not 10.0 <= args.load_mass <= 400.0:     # (a NaN fails too) below the 4 N contact limit
        raise RobobkError(f"--load-mass: expected 10..400 g (lighter reads too few counts, "
                          f"heavier trips the contact limit), found {args.load_mass:g}")
    poses = load_poses(scenario=default_scenario())
    home_q = poses["home"]
    arm = default_arm()
    opts = load_options(args.hardware, home_q if args.port == "sim" else None)
    answers = None
    if args.answers:
        import io

        from petri.limits import read_bounded

        try:
            text = read_bounded(args.answers, "an answers file", MAX_ANSWERS_BYTES).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise RobobkError(f"--answers {args.answers}: expected UTF-8 text, found a byte "
                              f"0x{exc.object[exc.start]:02x} at offset {exc.start}") from None
        answers = io.StringIO(text)
    sim = None
    try:
        if args.port == "sim":
            from ..hardware.sim import SimFirmware

            # in lockstep: the firmware's time passes as the doctor polls it, so a loaded
            # host neither starves its watchdog nor runs out its waits
            sim = SimFirmware(clock="lockstep", limit_at=dict(enumerate(opts.sim_limit_at)))
            link = Link(sim.port, timeout=2.0, heartbeat=None, sim_clock=sim.clock)
        else:
            link = Link(args.port)
        with link:
            maker = (SimMaker(sim, arm) if sim is not None and answers is None
                     else TerminalMaker(answers or sys.stdin, sys.stderr))
            report = run_doctor(link, maker, arm, home_q, opts, load_mass_g=args.load_mass)
    finally:
        if sim is not None:
            sim.close()
        if answers is not None:
            answers.close()
    result = report.to_dict()
    if report.ok and "hardware_file" in report.measured:
        text = ("# written by robobk doctor: the arm's homing, measured on this arm\n"
                + yaml.safe_dump(report.measured["hardware_file"], sort_keys=False,
                                 default_flow_style=None))
        out.write_text(text, encoding="utf-8")
        result["hardware_file"] = str(out)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for c in report.checks:
            print(f"{'ok  ' if c['ok'] else 'FAIL'} {c['name']:<22} {c['detail']}")
        print(f"robobk doctor --port {args.port}: {'all checks passed' if report.ok else 'FAILED'}"
              + (f"; wrote {out}" if "hardware_file" in result else ""))
    return 0 if report.ok else 1
