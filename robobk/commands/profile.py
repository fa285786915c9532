"""``robobk profile``: per-person settings and meal histories (SQLite; docs/panel.md, "Profiles").

    robobk profile add NAME [--bites N] [--stand-off-mm MM] [--approach-speed-mm-s V] ...
    robobk profile set NAME [--bites N] ... [--clear KEY]
    robobk profile list
    robobk profile show NAME [--json]
    robobk profile remove NAME

``add`` and ``set`` check every value against its range and the meal's envelope (the stand-off
beyond P12's keep-out, the approach under the near-face governor: the checks every meal passes
before it moves) and store nothing otherwise: exit 2 with the reason.  ``--db FILE`` (every
sub-command; default ``$ROBOBK_PROFILES``, else ``~/.local/share/robobk/profiles.sqlite``).
``robobk simulate``, ``run`` and ``serve`` take ``--profile NAME`` (and ``--profiles FILE``).
"""

from __future__ import annotations

import json

__all__ = ["register", "run"]

_FLAGS = {  # column -> (flag, type help)
    "bites": "--bites", "stand_off_mm": "--stand-off-mm",
    "approach_speed_mm_s": "--approach-speed-mm-s", "speed_scale": "--speed-scale",
    "eye_distance_mm": "--eye-distance-mm", "mouth_open": "--mouth-open", "voice": "--voice",
    "scan_s": "--scan-s", "long_press_s": "--long-press-s",
}


def _bool(text: str) -> bool:
    import argparse

    t = text.strip().lower()
    if t in ("on", "yes", "true", "1"):
        return True
    if t in ("off", "no", "false", "0"):
        return False
    raise argparse.ArgumentTypeError(f"expected on or off, found {text!r}")


def _num(text: str) -> float:
    import argparse
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, found {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, found {text!r}")
    return v


def _int(text: str) -> int:
    import argparse

    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, found {text!r}") from None


def register(subparsers) -> None:
    from ..profiles.store import FIELDS

    p = subparsers.add_parser("profile", help="per-person settings and meal histories (SQLite)",
                              description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")

    def db(q):
        q.add_argument("--db", metavar="FILE", default=None,
                       help="the profiles database (default $ROBOBK_PROFILES, else "
                            "~/.local/share/robobk/profiles.sqlite)")

    for name, text in (("add", "store a new person's settings"),
                       ("set", "change a stored person's settings")):
        q = sub.add_parser(name, help=text)
        q.add_argument("name")
        for col, flag in _FLAGS.items():
            kind, lo, hi, lo_ex, meaning = FIELDS[col]
            typ = {"int": _int, "float": _num, "bool": _bool}[kind]
            rng = "on or off" if kind == "bool" else (
                f"{'>' if lo_ex else '>='} {lo:g}, <= {hi:g}")
            q.add_argument(flag, dest=col, type=typ, default=None,
                           metavar="ON|OFF" if kind == "bool" else "X",
                           help=f"{meaning} ({rng})")
        if name == "set":
            q.add_argument("--clear", action="append", default=[], metavar="KEY",
                           choices=list(FIELDS), help="forget a setting (the files' value again)")
        q.add_argument("--scenario", metavar="FILE", default=None,
                       help="check the envelope against this scenario (default the shipped one)")
        q.add_argument("--config", metavar="FILE", default=None,
                       help="... and this supervisor configuration")
        db(q)
    q = sub.add_parser("list", help="the stored profiles")
    db(q)
    q = sub.add_parser("show", help="a profile's settings and its latest meals")
    q.add_argument("name")
    q.add_argument("--meals", type=_int, default=10, metavar="N", help="meals shown (default 10)")
    q.add_argument("--json", action="store_true")
    db(q)
    q = sub.add_parser("remove", help="delete a profile and its meal history")
    q.add_argument("name")
    db(q)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..profiles.store import FIELDS, Profile, ProfileStore, envelope_check, validate

    store = ProfileStore(args.db, create=args.action in ("add", "set"))
    try:
        if args.action in ("add", "set"):
            given = {k: getattr(args, k) for k in FIELDS if getattr(args, k) is not None}
            if args.action == "add":
                new = Profile(args.name, **given)
            else:
                from dataclasses import replace

                new = replace(store.get(args.name), **given,
                              **{k: None for k in args.clear})
            new = validate(new, store.where(args.name))
            envelope_check(new, args.scenario, args.config)     # nothing stored otherwise
            store.add(new, replace_existing=args.action == "set")
            _print_profile(store.get(args.name))
        elif args.action == "list":
            for p in store.list():
                s = p.settings()
                print(f"{p.name:<20} " + (", ".join(f"{k}={_fmt(v)}" for k, v in s.items())
                                          or "(the files' values)"))
        elif args.action == "show":
            p = store.get(args.name)
            meals = store.meals(args.name, args.meals)
            if args.json:
                print(json.dumps({"name": p.name, "settings": p.settings(), "meals": meals}))
            else:
                _print_profile(p)
                print(f"meals ({len(meals)} latest):" if meals else "meals: none yet")
                for m in meals:
                    print(f"  {m['started']}  {m['command']:<8} {m['bites_delivered']}/"
                          f"{m['bites_requested']} bites  {m['duration_s']:g} s  "
                          f"{m['pauses']} pauses  faults: {', '.join(m['faults']) or 'none'}  "
                          f"ended in {m['final_place']}")
        elif args.action == "remove":
            store.remove(args.name)
            print(f"removed {args.name}")
    finally:
        store.close()
    return 0


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    return f"{v:g}" if isinstance(v, float) else str(v)


def _print_profile(p) -> None:
    from ..profiles.store import FIELDS

    print(f"profile {p.name}")
    for k in FIELDS:
        v = getattr(p, k)
        print(f"  {k:<20} {_fmt(v) if v is not None else '- (the files’ value)'}")
