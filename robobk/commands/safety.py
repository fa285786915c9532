"""``robobk safety``: a randomised fault campaign against the supervisor and a plant.

Draws N scenarios from the seed (a person's behaviour, where the person sits, one or more
faults at random moments), runs each on the Drake plant (or the firmware in simavr) and
checks after every step that the marking is one the model checker reached, that the
firing is one the net allows, and P10–P13; prints a table per fault type and writes an
HTML report.  Failing scenarios are shrunk to the fewest faults that still fail; their
logs are written and the command that replays each is printed.

Exit status: 0 no violation, 1 a violation, 2 bad input.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..argtypes import integer

__all__ = ["register", "run", "MAX_SCENARIOS", "MAX_JOBS", "local_cpus"]

#: the most scenarios one campaign draws (about a day of one core at ~1 s a scenario); the
#: campaign keeps every result in memory
MAX_SCENARIOS = 100_000
#: the most workers a campaign asks for on a remote Dask scheduler; local workers
#: (processes, ``--cluster local``) are capped at the CPUs this process may run on
MAX_JOBS = 256


def local_cpus() -> int:
    """CPUs this process may run on (its affinity mask; ``os.cpu_count()`` elsewhere)."""
    import os

    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def register(subparsers) -> None:
    p = subparsers.add_parser("safety", help="randomised fault campaign (P10-P13, the net, "
                              "the model checker's markings)",
                              description=__doc__.split("\n\n")[1])
    p.add_argument("--scenarios", type=integer(), default=100, metavar="N",
                   help="scenarios to run (default 100)")
    p.add_argument("--seed", type=int, default=1, metavar="S", help="campaign seed (default 1)")
    p.add_argument("--plant", choices=("drake", "sim"), default="drake",
                   help="drake: the Drake-simulated arm; sim: the firmware in simavr")
    p.add_argument("--camera", choices=("sensor", "pixels"), default="sensor",
                   help="sensor: the simulated sensor reports face and food (fast); pixels: "
                        "the plant renders and the vision pipeline finds them, the camera "
                        "faults act on the images (Drake plant only)")
    p.add_argument("--faults", metavar="KIND,...", default=None,
                   help="draw the faults from these kinds only (comma-separated; each one the "
                        "plant injects, docs/safety-campaign.md); default every kind")
    p.add_argument("--jobs", type=integer(), default=1, metavar="J",
                   help="worker processes (default 1)")
    p.add_argument("--cluster", metavar="ADDR", default=None,
                   help="run on Dask: 'local' starts a LocalCluster of J workers, an address "
                        "(tcp://host:8786) joins a running scheduler")
    p.add_argument("--out", metavar="DIR", default="runs/safety",
                   help="report, results and failing logs (default runs/safety)")
    p.add_argument("--supervisor", metavar="FILE", default=None,
                   help="supervisor configuration and safety limits "
                        "(default models/supervisor.yaml)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..campaign.engine import ProgressBar, run_campaign
    from ..campaign.report import text_table, write_html
    from ..campaign.runner import CampaignSettings, _plan
    from ..errors import RobobkError

    if not 1 <= args.scenarios <= MAX_SCENARIOS:
        raise RobobkError(f"--scenarios: expected an integer within 1..{MAX_SCENARIOS}, found "
                          f"{args.scenarios}")
    remote = args.cluster is not None and args.cluster != "local"
    cap = MAX_JOBS if remote else min(MAX_JOBS, local_cpus())
    if not 1 <= args.jobs <= cap:
        where = ("a remote scheduler's maximum" if remote else
                 "the CPUs this machine gives this process")
        raise RobobkError(f"--jobs: expected an integer within 1..{cap} ({where}), found {args.jobs}")
    if args.seed < 0:
        raise RobobkError(f"--seed: expected a non-negative integer, found {args.seed}")
    if args.supervisor is not None and not Path(args.supervisor).is_file():
        raise RobobkError(f"--supervisor: expected an existing file, found no {args.supervisor}")
    if args.camera == "pixels" and args.plant != "drake":
        raise RobobkError(f"--camera pixels: expected --plant drake (the plant that renders), "
                          f"found --plant {args.plant}")
    if args.plant == "sim":
        from ..hardware.sim import build_firmware
        build_firmware("sim")               # a missing avr-gcc or simavr: one message, exit 2
    faults = None
    if args.faults is not None:
        from ..campaign.scenarios import fault_kinds_for

        known = fault_kinds_for(args.plant, args.camera)
        faults = [k.strip() for k in args.faults.split(",") if k.strip()]
        bad = [k for k in faults if k not in known]
        if not faults or bad:
            raise RobobkError(f"--faults: expected fault kinds the {args.plant} plant injects "
                              f"({', '.join(known)}), found {', '.join(bad) or 'none'}")
    settings = CampaignSettings(plant=args.plant, supervisor_file=args.supervisor,
                                camera=args.camera, faults=faults)
    plan = _plan(settings)                  # every pre-run check, before any worker starts
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    bar = None if args.quiet else ProgressBar(sys.stderr)
    res = run_campaign(args.scenarios, args.seed, settings, jobs=args.jobs,
                       cluster=args.cluster, progress=bar, out_dir=out)
    summary = res.to_json()
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str) + "\n")
    with open(out / "results.jsonl", "w", encoding="utf-8") as f:
        for r in res.results:
            f.write(json.dumps(r, separators=(",", ":"), default=str) + "\n")
    report = write_html(out / "report.html", summary, res.results, plan.limits)
    if args.json:
        print(json.dumps(summary, indent=1, default=str))
    else:
        print(f"robobk safety: {summary['scenarios']} scenarios, seed {args.seed}, plant "
              f"{args.plant}, camera {args.camera}, {res.workers}, {summary['wall_s']} s")
        print(text_table(summary))
        if summary["missing_faults"]:
            print(f"not injectable on this plant yet: {', '.join(summary['missing_faults'])}")
        if "worst_pulse_latency_s" in summary:
            w = summary["worst_pulse_latency_s"]
            print("worst e-stop press to last step pulse (simulated firmware, presses during "
                  f"a move): {'none pressed during a move' if w is None else f'{w * 1000:.3f} ms'}")
        print(f"{len(summary['violations'])} violations; report {report}")
    for f in res.failures:
        print(f"robobk safety: scenario {f['scenario']} failed "
              f"({f['violations'][0]['check']}: {f['violations'][0]['message']}); shrunk to "
              f"{len(f['shrunk_faults'])} fault(s); replay: {f.get('replay', '(no log)')}",
              file=sys.stderr)
    return 1 if summary["violations"] else 0
