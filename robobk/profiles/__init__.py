"""Per-person profiles and meal histories in SQLite (``robobk profile``; docs/panel.md, "Profiles")."""

from .store import (FIELDS, Profile, ProfileStore, default_db, envelope_check,  # noqa: F401
                    meal_record)

__all__ = ["FIELDS", "Profile", "ProfileStore", "default_db", "envelope_check", "meal_record"]
