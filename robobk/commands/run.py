"""``robobk run --port PORT|sim``: the feeding supervisor on the firmware.

Runs the feeding net's supervisor with :class:`~robobk.plants.serial.SerialPlant`: on the
real arm (``--port /dev/ttyACM0``, any pyserial URL) or on the firmware in simavr
(``--port sim``).  A Drake digital twin follows the joint positions the firmware reports,
so the collision and safety checks keep working.  The detectors find the face, the mouth
and the food on pixels: from ``--camera SRC`` (a real camera: index, device, URL, or a
recording), or, without it, on the twin's rendered view (``--no-camera``, with ``--port sim``
only: the twin's simulated sensor instead; ``--no-twin`` and no camera: nothing sees, the vision places
time out).  A camera that cannot be opened fails before anything moves (exit 2).

Every time limit (place timeouts, homing and parking, the run's own limit) is measured on
the plant's clock: simulated time under simavr (the firmware runs in lockstep with the
host, so a loaded host slows the meal instead of failing it), wall time on the arm.

Progress: one line on stderr per state change of the net and per bite delivered (``--quiet``:
none).  Every run keeps its JSONL log, ``summary.json`` and ``summary.html`` under ``--out``
(default ``runs/run-<time>``; results already there are never overwritten).

Exit status: 0 every requested bite was delivered and the net ended at home (X0) with no
safety property violated; 1 otherwise (the summary's ``why`` names each place that timed
out and each fault); 2 bad input (a missing or busy port, a bad file).
"""

from __future__ import annotations

import json
import math
import sys
import time

from ..argtypes import integer, number
from ..profiles.cli import add_profile_options, load_profile, record_meal


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "run", help="run the feeding supervisor on the firmware (a serial port or 'sim')",
        description=__doc__.split("\n\n")[1])
    p.add_argument("--port", required=True,
                   help="serial port or pyserial URL (/dev/ttyACM0, socket://host:port), "
                        "or 'sim' for the firmware in simavr")
    p.add_argument("--bites", type=integer(0, 1000), default=None,
                   help="bites to deliver (default the profile's, else 1)")
    p.add_argument("--hardware", metavar="FILE", default=None,
                   help="the hardware file robobk doctor wrote (required on a real port: the "
                        "home positions it measured; firmware/hardware.example.yaml)")
    p.add_argument("--scenario", metavar="FILE", default=None,
                   help="scenario file (default models/scenario.yaml)")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="supervisor configuration (default models/supervisor.yaml)")
    p.add_argument("--person", metavar="SCRIPT", default=None,
                   help="the twin's person script (a file or a name such as estop)")
    p.add_argument("--no-twin", action="store_true", help="no Drake digital twin")
    p.add_argument("--camera", metavar="SRC", default=None,
                   help="the arm camera: index (0), device (/dev/video0), URL, video or image "
                        "folder (required on a real arm; with --port sim the default is the "
                        "twin's rendered view)")
    p.add_argument("--no-camera", action="store_true",
                   help="no detectors: the twin's simulated sensor stands in (--port sim only)")
    p.add_argument("--camera-file", metavar="FILE", default=None,
                   help="the camera's intrinsics and mount (default models/camera.yaml)")
    p.add_argument("--max-time", type=number(0, 1e6), default=None, metavar="S",
                   help="the run's limit in seconds of plant time (simulated under simavr; "
                        "default 90 per bite + 30, times --timeout-scale)")
    p.add_argument("--timeout-scale", type=number(0.1, 100), default=1.0, metavar="F",
                   help="multiply every place timeout by F (real hardware with a slow "
                        "camera or host; not needed under simavr; default 1)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write log.jsonl, summary.json and summary.html here (default "
                        "runs/run-<time>; a directory with a run's results is refused)")
    p.add_argument("--log", metavar="FILE", default=None,
                   help="write the JSONL log here instead of DIR/log.jsonl")
    add_profile_options(p)
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true",
                   help="no progress lines (each state change and bite, on stderr)")
    p.set_defaults(func=run)


def _out_dir(args):
    """``(out, log path)``: ``--out`` or a new ``runs/run-<time>`` (a second run in the same
    second gets ``-2``, ``-3``...); an existing run's results are never overwritten."""
    from pathlib import Path

    from ..errors import RobobkError
    from ..supervisor import JsonlLog

    if args.out:
        out = Path(args.out)
    else:
        base = Path("runs") / time.strftime("run-%Y%m%d-%H%M%S")
        out, k = base, 1
        while out.exists():
            k += 1
            out = base.with_name(f"{base.name}-{k}")
    log_path = Path(args.log) if args.log else out / "log.jsonl"
    JsonlLog.check_path(log_path)          # a directory or an existing log: before the port
    for name in ("summary.json", "summary.html", "log.jsonl"):
        if (out / name).exists():
            raise RobobkError(f"--out {out}: expected a directory without a run's results, "
                              f"found {out / name} (choose a new --out)")
    from ..config.paths import check_writable
    check_writable(log_path, "--log" if args.log else "--out")
    return out, log_path


def _progress(stream):
    """One line per state change and per bite delivered: ``t=  12.3 s  X2  bites 0/1``."""
    seen = {"place": None, "bites": -1}

    def show(sup, meal):
        if sup.place == seen["place"] and meal.bites_delivered == seen["bites"]:
            return
        seen["place"], seen["bites"] = sup.place, meal.bites_delivered
        stream.write(f"t={sup.now():7.2f} s  place {sup.place:<4} "
                     f"bites {meal.bites_delivered}/{meal.bites}\n")
        stream.flush()

    return show


def run_limit(args) -> float:
    """The run's limit in plant time: ``--max-time``, or 90 s per bite + 30 s stretched by
    ``--timeout-scale`` like every place timeout."""
    if args.max_time is not None:
        return args.max_time
    return (90.0 * args.bites + 30.0) * args.timeout_scale


def _dry_assemble(plan) -> None:
    """Bind the plan to the ideal plant once: what only a supervisor checks (the bindings,
    the action table) fails here, before a serial port is opened."""
    from ..meal import assemble
    from ..plants.ideal import IdealPlant
    from ..sim.perception import SimulatedPerception

    plant = IdealPlant(q0=plan.poses["home"])
    try:
        assemble(plan, plant, perception=SimulatedPerception())   # bound, never stepped
    finally:
        plant.close()


def _write_report(out, summary, plant, sup, a, port) -> None:
    """``summary.json`` and ``summary.html`` in ``out``; before the plant is closed (the
    report reads the supervisor's clock, which is the plant's)."""
    from types import SimpleNamespace

    from ..sim.report import write_html

    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n",
                                      encoding="utf-8")
    write_html(out / "summary.html", SimpleNamespace(plant=plant, supervisor=sup,
                                                     timeline=a.trail, meal=a.meal),
               summary, heading=f"Meal on {port}")


def run(args) -> int:
    from ..config.options import load_options
    from ..errors import RobobkError
    from ..audit import TrajectoryRecorder
    from ..config.crosscheck import check_person_script
    from ..meal import assemble, meal_ended, outcome, plan_meal
    from ..plants.serial import SerialPlant
    from ..sim.person import load_person
    from ..supervisor import JsonlLog

    profile, store = load_profile(args)
    if args.bites is None:
        args.bites = profile.bites if profile is not None and profile.bites is not None else 1
    if args.bites < 1:
        raise RobobkError(f"--bites: expected a positive integer, found {args.bites}")
    if not (math.isfinite(args.timeout_scale) and args.timeout_scale > 0):
        raise RobobkError(f"--timeout-scale: expected a positive number, found {args.timeout_scale}")
    if args.max_time is not None and not (math.isfinite(args.max_time) and args.max_time > 0):
        raise RobobkError(f"--max-time: expected a positive number of seconds, found {args.max_time}")
    # every file is read and every pre-run check passes before a port is opened
    plan = plan_meal(args.bites, args.scenario, None, args.config, firmware=True,
                     timeout_scale=args.timeout_scale, profile=profile)
    poses, sc = plan.poses, plan.scenario
    out, log_path = _out_dir(args)
    # a real arm homes to what doctor measured and stored, never to defaults: the file is
    # required here, and the board's EEPROM must agree once the port is open
    opts = load_options(args.hardware, poses["home"] if args.port == "sim" else None,
                        measured=args.port != "sim")
    if args.camera and args.no_camera:
        raise RobobkError("--camera and --no-camera: expected one of them, found both")
    from ..vision.camera import load_camera
    from ..vision.params import load_vision_params
    camera_model = load_camera(args.camera_file)
    vparams = load_vision_params()
    real_arm = args.port != "sim"
    if args.no_twin:
        person = None
    elif real_arm and args.person is None:
        # the twin of a real arm invents no person: the real one is in front of the camera
        from ..sim.person import Behaviour, PersonScript, Trigger
        person = PersonScript(name="none (real arm)", behaviours=[
            Behaviour(do="leave_view", when=Trigger(at_s=0.0), away_m=2.0)])
    else:
        person = load_person(args.person)
    if person is not None and args.person is not None:
        check_person_script(plan.net, person, args.person)
    _dry_assemble(plan)                    # bindings, actions, the supervisor: before the port
    if real_arm and (args.no_camera or (args.camera is None and not args.no_twin)):
        # a real arm acts on its own camera: the twin's rendered view and the simulated sensor
        # see the twin's invented person, not the one in front of the spoon (without a twin
        # and a camera the arm sees no face at all, and never approaches)
        raise RobobkError("--camera: a real arm acts on its own camera; expected --camera SRC "
                          "(an index, a device, a URL, a video or an image folder), found "
                          + ("--no-camera" if args.no_camera else "none")
                          + " (the twin's view and the simulated sensor are for --port sim only)")
    quiet = args.quiet                     # progress goes to stderr: --json's stdout stays one object
    say = None if quiet else (lambda line: print(line, file=sys.stderr, flush=True))
    source = None
    if args.camera:
        from ..vision.sources import open_source
        source = open_source(args.camera)          # CameraError (exit 2) before anything moves
    twin = None
    if not args.no_twin:
        from ..plants.drake import DrakePlant, DrakePlantOptions

        render = source is None and not args.no_camera
        twin = DrakePlant(sc, person, DrakePlantOptions(camera=render, camera_file=args.camera_file),
                          q0=poses["home"], limits=plan.limits)
    # the twin's safety monitor judges the run from homing on: its trajectory goes to the log
    # (robobk replay --audit), held until the log exists
    recorder = TrajectoryRecorder(None, twin.monitor) if twin is not None else None
    try:
        from ..kinematics import default_arm
        arm = default_arm()                # the arm SerialPlant drives
        if args.no_camera:
            from ..sim.perception import SimulatedPerception
            perception = SimulatedPerception(camera_model)
        else:
            from ..vision.perception import CameraPerception
            from ..vision.pipeline import Vision
            perception = CameraPerception(Vision(camera_model, vparams, arm),
                                          bowl_W=getattr(twin, "bowl_W", None), arm=arm)
            if profile is not None and profile.eye_distance_mm is not None:
                perception.vision.set_eye_distance(profile.eye_distance_mm / 1000.0)
        # every file and option has been read and checked: now the port is opened
        if say is not None:
            say(f"robobk run: opening {args.port}, homing every joint (up to "
                f"{opts.home_timeout_s:g} s), then the meal; log and report in {out}")
        plant = SerialPlant(args.port, arm=arm, options=opts, twin=twin,
                            require_stored_home=real_arm, limits=plan.limits)
    except BaseException:
        if source is not None:
            source.close()
        raise
    if source is not None:
        from ..vision.sources import ExternalCamera
        plant = ExternalCamera(plant, source, vparams.stale_s)
    try:
        out.mkdir(parents=True, exist_ok=True)
        log = JsonlLog(str(log_path))
        a = assemble(plan, plant, log, {"port": args.port, "bites": args.bites,
                                        "twin": twin is not None, "camera": args.camera or
                                        ("simulated sensor" if args.no_camera else "twin")},
                     twin=twin, perception=perception)
        sup, meal = a.supervisor, a.meal
        if twin is not None and real_arm:
            twin.mouth_source = lambda: meal.mouth     # P12 on the twin: the detected mouth
        if recorder is not None:
            recorder.bind(log, sup.now())
        until = meal_ended(plant, 2.0)
        limit = run_limit(args)
        wall0, started = time.monotonic(), time.time()
        sup.post("u1", source="user", data={"note": f"robobk run --port {args.port}"})
        if say is not None:
            say(f"homed; the meal starts ({args.bites} bite{'s' if args.bites > 1 else ''}, "
                f"at most {limit:g} s)")
        show = None if quiet else _progress(sys.stderr)
        if show is not None:
            show(sup, meal)                # the place the meal starts from
        finished = sup.run(until, sup.now() + limit,
                           on_step=None if show is None else (lambda s: show(s, meal)))
        if recorder is not None:
            recorder.finish(sup.now())
        sup.close()
        record_meal(store, profile, sup, meal, "run", started, log_path)
        summary = {
            "port": args.port, "finished": bool(finished), "final_place": sup.place,
            "bites_requested": args.bites, "bites_delivered": meal.bites_delivered,
            "trail": [p for _, p in a.trail], "fired": len(sup.fired), "rejected": len(sup.rejected),
            "wall_time_s": round(time.monotonic() - wall0, 2), "plant": plant.snapshot(),
            "link": dict(plant.link.stats),
        }
        if twin is not None:
            mon = twin.monitor.summary()
            summary["violations"] = mon["violations"]
            summary["peak_speed_near_face_mps"] = mon["peak_speed_near_face_mps"]
        v = getattr(perception, "vision", None)
        summary["vision"] = {"perception": perception.name,
                             "detector": None if v is None else v.name,
                             "frames": None if v is None else v.frames,
                             "faces_rejected": None if v is None else v.track.rejected}
        summary["plant_time_s"] = round(sup.now(), 2)
        if not finished:
            summary["timed_out_after_s"] = limit
        verdict = outcome(a, summary.get("violations", ()))
        summary["ok"], summary["why"] = verdict["ok"], verdict["why"] + (
            "" if finished else f"; the run's limit of {limit:g} s of plant time passed")
        summary["safety_verdict"] = ("unjudged (no twin)" if twin is None else
                                     "fail" if summary["violations"] else "pass")
        summary["log"], summary["html"] = str(log_path), str(out / "summary.html")
        _write_report(out, summary, twin if twin is not None else plant, sup, a, args.port)
    finally:
        plant.close()
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        print(f"robobk run --port {args.port}: {' -> '.join(summary['trail'])}")
        print(f"  bites delivered {summary['bites_delivered']}/{args.bites}, "
              f"final place {summary['final_place']}, {summary['plant_time_s']} s of plant "
              f"time in {summary['wall_time_s']} s")
        print(f"  {'ok' if summary['ok'] else 'FAILED'}: {summary['why']}")
        print(f"  log {summary['log']}, report {summary['html']}")
    ok = summary["ok"] and summary["finished"]
    sys.stdout.flush()
    return 0 if ok else 1
