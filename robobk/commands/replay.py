"""``robobk replay LOG``: check a supervisor log's keyed chain, then re-run or audit it.

First the log's chain is checked under this installation's log key: the
first record altered, removed, reordered or appended is named, and whether
the log ended with its end record.  Then, by default, the logged events are fed to a fresh supervisor on
the same net (the net file's SHA-256 must match the log's).  With ``--rerun``
the whole simulated meal the log's start record describes (bites, scenario,
person, seed, camera, net, configuration) is run again, and its firings (transition,
event, source, plant time) must equal the log's, record for record (a campaign
scenario on the simulated firmware: the plant times within
:data:`SIM_RERUN_TOLERANCE_S`), and so must the violations it records.  With
``--audit`` the runtime safety properties P10–P13 and the safety figures are
recomputed from the trajectory the log records, and compared with the run's
own summary.

Exit status 0: intact, authenticated, ended cleanly, same firings (or same
audit) and no violation; 1: the chain is broken, sealed with
another key or with none (``robobk-log/2``), the log did not end cleanly, the
outcomes differ (the first difference is printed), or the rerun or the
audit confirms the log's violations; 2: the log, the log key or a file the log names is
missing or malformed.
"""

from __future__ import annotations

import json
import sys

__all__ = ["register", "run", "rerun_meal", "rerun_tolerance_s", "SIM_RERUN_TOLERANCE_S"]


def register(subparsers) -> None:
    p = subparsers.add_parser("replay", help="re-run a supervisor log and check the firings",
                              description=__doc__.split("\n\n")[1])
    p.add_argument("logs", metavar="LOG", nargs="+",
                   help="JSONL log written by the supervisor; several (runs/simulate-*/log.jsonl) "
                        "are replayed one after the other, each reported under its name")
    p.add_argument("--net", metavar="FILE", default=None,
                   help="net to replay against (default: the file the log names)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--rerun", action="store_true",
                      help="re-run the whole simulated meal and compare its firings")
    mode.add_argument("--audit", action="store_true",
                      help="recompute P10-P13 and the safety figures from the logged trajectory")
    mode.add_argument("--timed", action="store_true",
                      help="check the logged firing times against the timed properties (the "
                           "verified bounds) of the net's property file")
    p.add_argument("--properties", metavar="FILE", default=None,
                   help="with --timed: the property file (default: NAME.properties.yaml beside "
                        "the net)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(func=run)


def _firings(records):
    return [(r["transition"], r["event"]["signal"], r["event"]["source"], round(r["t"], 6))
            for r in records if r["kind"] == "fire"]


#: how far a firing's plant time may move when a scenario on the simulated firmware is re-run:
#: the host's heartbeat and link threads run on wall time, so the bytes they send reach the
#: firmware at slightly different simulated cycles from run to run (homing alone varied by up
#: to 23 ms); the transitions, events and sources must still be the same, in the same order
SIM_RERUN_TOLERANCE_S = 0.1


def _violations(records) -> list[dict]:
    """The violations a log records: its campaign verdict, else its safety monitor's summary."""
    for kind, get in (("campaign", lambda r: r.get("violations")),
                      ("safety", lambda r: (r.get("summary") or {}).get("violations"))):
        rec = next((r for r in records if r.get("kind") == kind), None)
        if rec is not None:
            found = get(rec)
            return [v for v in found if isinstance(v, dict)] if isinstance(found, list) else []
    return []


def _vkey(v: dict) -> tuple:
    return (v.get("check", v.get("property")), v.get("t"))


def same_violations(a, b, tol: float) -> bool:
    """Whether two lists of violations name the same checks in the same order, at the same
    plant times (within ``tol``)."""
    ka, kb = [_vkey(v) for v in a], [_vkey(v) for v in b]
    if len(ka) != len(kb):
        return False
    for (ca, ta), (cb, tb) in zip(ka, kb):
        if ca != cb:
            return False
        if isinstance(ta, (int, float)) and isinstance(tb, (int, float)):
            if abs(ta - tb) > tol + 1e-9:
                return False
        elif ta != tb:
            return False
    return True


def _vtext(vs) -> str:
    if not vs:
        return "none"
    return ", ".join(f"{c} at t={t}" for c, t in (_vkey(v) for v in vs[:5])) + \
        (f" and {len(vs) - 5} more" if len(vs) > 5 else "")


def rerun_tolerance_s(records) -> float:
    """The time tolerance of a rerun of this log: 0 (exact) but on the simulated firmware."""
    meta = records[0].get("meta") or {}
    settings = meta.get("settings") if isinstance(meta.get("settings"), dict) else {}
    return SIM_RERUN_TOLERANCE_S if settings.get("plant") == "sim" else 0.0


def rerun_meal(records):
    """Run the meal the log's start record describes; returns its in-memory records."""
    from ..errors import DataFileError
    from ..sim.runner import run_meal

    meta = records[0].get("meta") or {}
    if meta.get("runner") == "robobk safety":           # a campaign scenario
        from ..campaign.runner import rerun_records
        return rerun_records(meta)
    if meta.get("runner") != "robobk simulate":
        raise DataFileError(None, "line 1", "a start record written by robobk simulate or "
                            "robobk safety (only a simulated meal can be re-run)",
                            f"runner {meta.get('runner')!r}")
    if not isinstance(meta.get("bites"), int) or isinstance(meta.get("bites"), bool):
        raise DataFileError(None, "line 1", "the number of bites in the start record's meta",
                            repr(meta.get("bites")))
    scenario = meta.get("scenario")
    result = run_meal(bites=meta["bites"], scenario=scenario, person=meta.get("person_file"),
                      seed=meta.get("seed", 0), camera=bool(meta.get("camera", False)),
                      net_path=meta.get("net_file"),
                      supervisor_path=meta.get("supervisor_file"),
                      mouth_open=bool(meta.get("mouth_open", False)))
    return result.supervisor.log.records


def _timed(records, args):
    """``robobk replay --timed``: the log's waits against the property file's timed bounds."""
    from petri.properties import load_properties

    from ..errors import DataFileError
    from ..supervisor.replay import net_for_log
    from ..timedlog import check_log, describe, properties_beside

    net = net_for_log(records, args.log, args.net)
    prop_path = args.properties or (properties_beside(net.source) if net.source else None)
    if prop_path is None:
        raise DataFileError(None, None, "a property file beside the net, or --properties FILE",
                            "none")
    res = check_log(records, load_properties(prop_path, net))
    return res["ok"] and res["checked"] > 0, {"ok": res["ok"], "mode": "timed", **res}, describe(res)


def run(args) -> int:
    """Each log in turn; the exit status is the worst (2 is raised for the first log that
    cannot be read, naming it)."""
    import argparse

    worst = 0
    for path in args.logs:
        if len(args.logs) > 1 and not args.json:
            print(f"== {path}", flush=True)
        code = _run_one(argparse.Namespace(**{**vars(args), "log": path}))
        worst = max(worst, code)
    return worst


def _run_one(args) -> int:
    from ..supervisor.log import read_log, verify_chain
    from ..supervisor.replay import net_for_log, replay_events

    chain = verify_chain(args.log)
    if not chain.ok:
        out = {"ok": False, "mode": "chain", "record": chain.record, "problem": chain.problem}
        _print(args, out, chain.describe(), False)
        return 1
    records = read_log(args.log)
    if args.rerun:
        net_for_log(records, args.log, args.net)          # the net must be the one the run used
        again = rerun_meal(records)
        a, b = _firings(records), _firings(again)
        tol = rerun_tolerance_s(records)
        diff = next((i for i, (x, y) in enumerate(zip(a, b))
                     if x[:3] != y[:3] or abs(x[3] - y[3]) > tol + 1e-9), None)
        if diff is None and len(a) != len(b):
            diff = min(len(a), len(b))
        va, vb = _violations(records), _violations(again)
        same_v = same_violations(va, vb, tol)
        ok = diff is None and same_v and not vb
        out = {"ok": ok, "mode": "rerun", "firings": len(a), "rerun_firings": len(b),
               "violations": va, "rerun_violations": vb, "same_violations": same_v,
               "time_tolerance_s": tol,
               "max_time_difference_s": round(max((abs(x[3] - y[3]) for x, y in zip(a, b)),
                                                  default=0.0), 6)}
        if diff is not None:
            out["first_difference"] = {"index": diff, "log": a[diff] if diff < len(a) else None,
                                       "rerun": b[diff] if diff < len(b) else None}
        times = "times" if tol == 0 else f"times within {tol:g} s (the simulated firmware)"
        if diff is not None:
            msg = (f"rerun differs at firing {diff}: log {out['first_difference']['log']}, "
                   f"rerun {out['first_difference']['rerun']}")
        elif not same_v:
            msg = (f"rerun differs in its violations: the log records {_vtext(va)}, the rerun "
                   f"found {_vtext(vb)}")
        elif vb:
            msg = (f"rerun reproduces the failure: {len(a)} firings, same transitions, events "
                   f"and {times}, and the same violations: {_vtext(vb)}")
        else:
            msg = (f"rerun ok: {len(a)} firings, same transitions, events and {times}; "
                   f"no violation")
    elif args.audit:
        from ..audit import audit

        res = audit(records)
        s = res["summary"]
        verdict = res["verdict"]
        ok = res["same_as_run"] and verdict == "pass"   # a confirmed failure is still a failure
        out = {"ok": ok, "mode": "audit", **res}
        msg = (f"audit of {res['samples']} samples: P10-P13 {verdict}; min mouth distance "
               f"{s['min_mouth_distance_m']} m, peak speed near the face "
               f"{s['peak_speed_near_face_mps']} m/s, peak torque ratio {s['peak_torque_ratio']}")
        msg += ("; same as the run's summary" if res["same_as_run"] else
                "; the log has no safety summary to compare with" if res["run_summary"] is None else
                f"; DIFFERS from the run's summary (verdict {res['run_verdict']}) in "
                f"{', '.join(res['differences'])}")
    elif args.timed:
        ok, out, msg = _timed(records, args)
    else:
        net = net_for_log(records, args.log, args.net)
        res = replay_events(records, net)
        ok = res.ok
        out = {"ok": ok, "mode": "events", "events": res.events, "fired": res.fired,
               "mismatches": res.mismatches[:10]}
        msg = res.describe()
    out["chain"] = {"records": chain.records, "ended_cleanly": chain.ended_cleanly, "head": chain.head,
                    "authenticated": chain.authenticated, "key_id": chain.key_id}
    msg = f"{chain.describe()}\n{msg}"
    ok = ok and chain.ended_cleanly and chain.authenticated
    out["ok"] = ok
    _print(args, out, msg, ok)
    return 0 if ok else 1


def _print(args, out, msg, ok) -> None:
    if args.json:
        print(json.dumps(out))
    else:
        print(msg, file=sys.stdout if ok else sys.stderr)
