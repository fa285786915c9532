"""Profiles on the web panel: the person chosen at the start, their settings and meal history.

``GET /api/profile``   ``{"name", "settings", "meals", "profiles", "editable"}`` (``name``
                       null: no profile; ``profiles``: the names stored)
``POST /api/profile``  ``{"name": NAME}``: this person's settings for the meal (the seat's
                       holder, only while the arm waits: the settings are locked in motion)

Choosing a person applies their bites, approach speed, stand-off and eye spacing through the
panel's own settings check (:func:`robobk.panel.settings.apply_settings`: the verified
envelope, only in X0, X9, X10); their mouth-open mode and switch timings are the ones
``robobk serve --profile NAME`` starts with.  After each meal (the arm back home with the meal
over, or the server stopped) a row goes to the person's history.
"""

from __future__ import annotations

import time

from starlette.concurrency import run_in_threadpool
from starlette.responses import JSONResponse
from starlette.routing import Route

from .store import ProfileStore, meal_record

__all__ = ["PanelProfiles", "profile_routes"]

#: the settings the panel applies when a person is chosen (apply_settings' names)
PANEL_KEYS = ("bites", "approach_speed_mm_s", "stand_off_mm", "eye_distance_mm")


class PanelProfiles:
    """The chosen profile of a :class:`~robobk.panel.session.PanelSession` and its history.

    The database is opened afresh for each use (the web server's threads and the loop's
    thread each get their own SQLite connection)."""

    def __init__(self, session, db_path, profile=None):
        self.session = session
        self.db_path = db_path
        self.profile = profile
        self._meal_start = None       # (wall time, plant time, len(fired)) of the running meal
        self._home = next((p for p, a in session.sup.bindings.items() if a == "park"), None)
        # a stop or a hold before any meal began (the server's own stop at shutdown) is no meal
        self._resting = {p for p, a in session.sup.bindings.items()
                         if a in ("park", "emergency_stop", "hold_for_confirmation")}
        session.sup.add_listener(self._on_record)

    def _store(self):
        return ProfileStore(self.db_path, create=False)

    def _on_record(self, kind, rec):
        """In the loop thread: a meal starts when the arm leaves home, ends when it is back."""
        if kind != "fire":
            return
        sup, place = self.session.sup, self.session.sup.place
        if self._meal_start is None and place not in self._resting:
            self._meal_start = (time.time(), sup.now(), len(sup.fired) - 1)
        elif self._meal_start is not None and place == self._home:
            self.record()

    def record(self) -> dict | None:
        """Write the running meal's row (nothing without a profile or a meal)."""
        if self._meal_start is None:
            return None
        started, t0, fired0 = self._meal_start
        self._meal_start = None
        if self.profile is None:
            return None
        sup, meal = self.session.sup, self.session.asm.meal
        rec = meal_record(sup, meal, "serve", started, self.session.asm.log_path,
                          since_fired=fired0, since_t=t0)
        store = self._store()
        try:
            store.add_meal(self.profile.name, rec)
        finally:
            store.close()
        return rec

    def view(self) -> dict:
        place = self.session.sup.place
        from ..panel.settings import EDITABLE_IN

        out = {"name": None, "settings": {}, "meals": [], "profiles": [],
               "editable": place in EDITABLE_IN}
        try:
            store = self._store()
        except Exception:             # no database yet: nobody to choose
            return out
        try:
            out["profiles"] = store.names()
            if self.profile is not None:
                out.update(name=self.profile.name, settings=self.profile.settings(),
                           meals=store.meals(self.profile.name, 10))
        finally:
            store.close()
        return out

    def choose(self, name: str, client: str) -> tuple[bool, str]:
        """In the loop thread: ``name``'s settings through the panel's settings check."""
        from ..errors import DataFileError
        from ..panel.settings import apply_settings

        sess = self.session
        try:
            store = self._store()
            try:
                p = store.get(name)
            finally:
                store.close()
        except DataFileError as exc:
            return False, str(exc)
        values = {k: v for k, v in p.settings().items() if k in PANEL_KEYS}
        from ..panel.settings import _vision

        if "eye_distance_mm" in values and _vision(sess.asm) is None:
            values.pop("eye_distance_mm")      # the simulated sensor has no eye spacing to set
        ok, out = apply_settings(sess.asm, sess.config, sess.sup.place, values)
        sess.sup.log.write("panel", sess.sup.now(), what="profile", source="user:web",
                           client=client, ok=ok, profile=name,
                           **({"values": out} if ok else {"reason": out}))
        if ok:
            self.profile = p
        return ok, ("" if ok else out)


def profile_routes(session, json_body, seat_refusal, seat, client_of, label) -> list:
    """The two routes above; the panel's own body reader and seat rules are passed in."""

    async def get(request):
        hook = getattr(session, "profiles", None)
        if hook is None:
            return JSONResponse({"name": None, "settings": {}, "meals": [], "profiles": [],
                                 "editable": False})
        return JSONResponse(await run_in_threadpool(hook.view))

    async def post(request):
        data, err = await json_body(request)
        if err is not None:
            return err
        hook = getattr(session, "profiles", None)
        name = data.get("name")
        if hook is None or not isinstance(name, str):
            return JSONResponse({"ok": False, "reason": "expected {\"name\": a stored profile} "
                                 "on a panel started with a profiles database"}, 400)
        cid = client_of(request)
        refusal = seat_refusal(cid) or (None if seat.claim(cid) else
                                        "view only: another client controls the arm")
        if refusal is not None:
            return JSONResponse({"ok": False, "reason": refusal}, 403)
        ok, why = await run_in_threadpool(session.in_loop, lambda: hook.choose(name, label(cid)))
        return JSONResponse({"ok": ok, **({} if ok else {"reason": why})}, 200 if ok else 422)

    return [Route("/api/profile", get, methods=["GET"]),
            Route("/api/profile", post, methods=["POST"])]
