"""The ``--profile NAME`` / ``--profiles FILE`` options of ``simulate``, ``run`` and ``serve``."""

from __future__ import annotations

__all__ = ["add_profile_options", "load_profile", "record_meal"]


def add_profile_options(p) -> None:
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="the person's stored settings (robobk profile; checked like every data "
                        "file before anything moves) and the meal's history")
    p.add_argument("--profiles", metavar="FILE", default=None,
                   help="the profiles database (default $ROBOBK_PROFILES, else "
                        "~/.local/share/robobk/profiles.sqlite)")


def load_profile(args):
    """``(profile, store)`` for ``--profile`` (``(None, None)`` without it); every value is
    checked as it is read (DataFileError: exit 2 before anything moves)."""
    name = getattr(args, "profile", None)
    if name is None:
        return None, None
    from .store import ProfileStore

    store = ProfileStore(getattr(args, "profiles", None), create=False)
    try:
        return store.get(name), store
    except BaseException:
        store.close()
        raise


def record_meal(store, profile, sup, meal, command: str, started: float, log=None) -> dict | None:
    """Write the meal's row to the person's history (nothing without a profile)."""
    if store is None or profile is None:
        return None
    from .store import meal_record

    rec = meal_record(sup, meal, command, started, log)
    store.add_meal(profile.name, rec)
    return rec
