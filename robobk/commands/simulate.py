"""``robobk simulate``: a whole meal on the Drake plant, with a summary, a log and plots.

Exit status: 0 when the run kept every runtime safety property (P10–P13),
1 when one was violated, 2 for bad input (a malformed scenario, person script,
net or configuration: the message names the file and the line).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from ..argtypes import SEED_MAX, integer, number
from ..profiles.cli import add_profile_options, load_profile, record_meal

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="run a simulated meal (supervisor + Drake plant + simulated person)",
        description="Run the feeding net's supervisor against the Drake-simulated arm and a "
                    "scripted person; print a summary, write the JSONL log and an HTML report.")
    p.add_argument("--bites", type=integer(0, 1000), default=None,
                   help="bites to deliver (default the profile's, else 3)")
    p.add_argument("--scenario", metavar="FILE", default=None,
                   help="scenario file (default models/scenario.yaml)")
    p.add_argument("--person", metavar="SCRIPT", default=None,
                   help="person script: a file, or a name such as estop, pause, stall, "
                        "turn_away, leave (models/person_<name>.yaml); default models/person.yaml")
    p.add_argument("--seed", type=integer(0, SEED_MAX), default=0, help="random seed (head sway phases)")
    p.add_argument("--net", metavar="FILE", default=None, help="net file (default models/feeding.net.yaml)")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="supervisor configuration (default models/supervisor.yaml)")
    p.add_argument("--camera", dest="camera", action="store_true", default=True,
                   help="render the arm camera (up to 10 Hz, when looked at); the detectors "
                        "decide on its pixels (default)")
    p.add_argument("--no-camera", dest="camera", action="store_false",
                   help="do not render: a simulated sensor (the simulator's truth) stands in "
                        "for the detectors")
    p.add_argument("--mouth-open", action="store_true",
                   help="open your mouth for the next bite: the approach starts when the person "
                        "opens the mouth in front of the camera, the bite counts when it closes "
                        "(models/panel.yaml mouth_open)")
    p.add_argument("--meshcat", action="store_true", help="show the arm live in Meshcat")
    p.add_argument("--meshcat-hold", type=number(0, 3600), default=0.0, metavar="S",
                   help="keep the Meshcat server up S seconds after the meal")
    p.add_argument("--max-time", type=number(0, 1e6), default=None, metavar="S",
                   help="simulated-time limit (default 60 s per bite + 60 s)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write log.jsonl, summary.json and summary.html here "
                        "(default runs/simulate-<time>)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    add_profile_options(p)
    p.set_defaults(func=run)


def _progress(stream):
    state = {"last": -1.0, "place": None}
    tty = stream.isatty()

    def show(sup, meal):
        t = sup.now()
        place = sup.place
        if place == state["place"] and t - state["last"] < (0.5 if tty else 10.0):
            return
        state["last"], state["place"] = t, place
        line = f"t={t:7.2f} s  place {place:<4}  bites {meal.bites_delivered}/{meal.bites}"
        if tty:
            stream.write("\r" + line + "   ")
        else:
            stream.write(line + "\n")
        stream.flush()

    return show


def run(args) -> int:
    from ..errors import RobobkError
    from ..sim.runner import run_meal

    profile, store = load_profile(args)
    if args.bites is None:
        args.bites = profile.bites if profile is not None and profile.bites is not None else 3
    if profile is not None and profile.mouth_open is not None and not args.mouth_open:
        args.mouth_open = profile.mouth_open
    if args.bites < 0:
        raise RobobkError(f"--bites: expected a number of bites >= 0, found {args.bites}")
    if args.max_time is not None and not args.max_time > 0:
        raise RobobkError(f"--max-time: expected simulated seconds > 0, found {args.max_time}")
    if args.meshcat_hold < 0:
        raise RobobkError(f"--meshcat-hold: expected seconds >= 0, found {args.meshcat_hold}")
    from ..supervisor import JsonlLog

    out = Path(args.out) if args.out else Path("runs") / time.strftime("simulate-%Y%m%d-%H%M%S")
    log_path = out / "log.jsonl"
    # an existing log is never deleted or overwritten, nor the summaries beside it; the
    # directory is created with the log, once every input has been checked
    JsonlLog.check_path(log_path)
    for name in ("summary.json", "summary.html"):
        if (out / name).exists():
            raise RobobkError(f"--out {out}: expected a directory without a run's results, "
                              f"found {out / name} (choose a new --out)")
    meshcat = None
    if args.meshcat:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
        print(f"meshcat: {meshcat.web_url()}", file=sys.stderr, flush=True)
    progress = None if (args.quiet or args.json) else _progress(sys.stderr)
    started = time.time()
    result = run_meal(bites=args.bites, scenario=args.scenario, person=args.person, seed=args.seed,
                      camera=args.camera, meshcat=meshcat, log_path=log_path,
                      net_path=args.net, supervisor_path=args.config, max_sim_s=args.max_time,
                      progress=progress, mouth_open=args.mouth_open, profile=profile)
    record_meal(store, profile, result.supervisor, result.meal, "simulate", started, log_path)
    if progress is not None and sys.stderr.isatty():
        sys.stderr.write("\n")
    s = dict(result.summary)
    s["log"] = str(log_path)
    s["html"] = str(out / "summary.html")
    (out / "summary.json").write_text(json.dumps(s, indent=2) + "\n", encoding="utf-8")
    from ..sim.report import write_html
    write_html(out / "summary.html", result, s)
    if args.json:
        print(json.dumps(s))
    else:
        _print_summary(s)
    if meshcat is not None and args.meshcat_hold > 0:
        time.sleep(args.meshcat_hold)
    return 0 if s["ok"] else 1


def _print_summary(s) -> None:
    print(f"outcome              {'ok' if s['ok'] else 'FAILED'}: {s['why']}")
    print(f"bites delivered      {s['bites_delivered']} of {s['bites_requested']}")
    if s["time_per_bite_s"]:
        print(f"time per bite        {', '.join(f'{x:.1f}' for x in s['time_per_bite_s'])} s")
    print(f"final place          {s['final_place']} (drives {'on' if s['drives_enabled'] else 'off'})")
    print(f"min mouth distance   {s['min_mouth_distance_m']} m (spoon bowl's nearest point; "
          f"centre {s['min_spoon_centre_distance_m']} m)")
    print(f"peak speed near face {s['peak_speed_near_face_mps']} m/s")
    print(f"peak torque / motor  {s['peak_torque_ratio']}")
    print(f"faults               {', '.join(f['event'] for f in s['faults']) or 'none'}")
    print(f"safety P10-P13       {s['safety_verdict']}")
    for v in s["violations"]:
        print(f"  {v['property']} at t={v['t']} s in {v['place']}: {v['message']}")
    print(f"simulated            {s['sim_time_s']} s in {s['wall_time_s']} s "
          f"({s['real_time_factor']}x real time)")
    print(f"log                  {s['log']}")
    print(f"report               {s['html']}")
