"""Profiles on the panel, in this process (the real session on the ideal plant at 50x behind the
real app over ASGI): a person chosen at the start, settings locked in motion, the meal history,
and Resume / Move away through the net."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robobk.panel.app import create_app
from robobk.panel.assembly import assemble
from robobk.panel.session import PanelSession
from robobk.profiles import Profile, ProfileStore
from robobk.profiles.panel import PanelProfiles

from .test_panel_hostile import A, _calls

DONE = lambda st: st["place"] == "X0" and st["meal_finished"]   # noqa: E731


@pytest.fixture
def served(tmp_path):
    db = tmp_path / "profiles.sqlite"
    store = ProfileStore(db)
    store.add(Profile("ann", bites=2, stand_off_mm=72.0, approach_speed_mm_s=20.0))
    store.close()
    s = PanelSession(assemble(plant="ideal", bites=1, log_path=tmp_path / "log.jsonl"),
                     time_scale=50.0)
    s.profiles = PanelProfiles(s, db)
    s.start()
    yield s, create_app(s), db
    s.shutdown()


def _beat_until(s, pred, timeout=60.0, app=None):
    """The page's heartbeat until ``pred``; with ``app``, the person's Next bite at the mouth
    (the ideal plant has nobody to take the food)."""
    import time

    end = time.monotonic() + timeout
    while time.monotonic() < end:
        s.seat.beat(A)
        if s.wait_for(pred, 0.2):
            return True
        if app is not None and s.state()["place"] == "X6":
            _calls(app, ("POST", "/api/events", {"signal": "u6"}, A))
    return False


def test_a_person_chosen_at_the_start_sets_the_meal_locked_in_motion_and_gets_a_history(served):
    s, app, db = served
    (st, view, _), = _calls(app, ("GET", "/api/profile", None, A))
    assert st == 200 and view["profiles"] == ["ann"] and view["name"] is None
    (st, ok, _), (_, view, _) = _calls(app, ("POST", "/api/profile", {"name": "ann"}, A),
                                       ("GET", "/api/profile", None, A))
    assert st == 200 and ok["ok"] and view["name"] == "ann"
    f = s.asm.meal.scenario.feeding
    assert (s.asm.meal.bites, f.stand_off_mm, f.linear_speed_mm_s) == (2, 72.0, 20.0)
    (st, _, _), = _calls(app, ("POST", "/api/profile", {"name": "nobody"}, A))
    assert st == 422
    assert _calls(app, ("POST", "/api/events", {"signal": "u1"}, A))[0][0] == 200
    assert s.wait_for(lambda st: st["place"] in ("X1", "X2", "X3"), 10.0)
    # in motion the settings are locked: a person chosen now changes nothing
    (st, no, _), = _calls(app, ("POST", "/api/profile", {"name": "ann"}, A))
    assert st == 422 and "only while the arm waits" in no["reason"]
    assert _beat_until(s, DONE, app=app)
    (_, view, _), = _calls(app, ("GET", "/api/profile", None, A))
    (meal,) = view["meals"]
    assert meal["command"] == "serve" and meal["bites_delivered"] == meal["bites_requested"] == 2
    assert meal["pauses"] == 0 and meal["faults"] == [] and meal["final_place"] == "X0"
    # the server's own stop at shutdown, with no meal running, adds no row
    assert _calls(app, ("POST", "/api/events", {"signal": "u8"}, A))[0][0] == 200
    assert s.profiles.record() is None and len(ProfileStore(db).meals("ann")) == 1


def test_resume_continues_the_approach_and_move_away_retracts_without_a_stop(served):
    s, app, _ = served
    post = lambda sig: _calls(app, ("POST", "/api/events", {"signal": sig}, A))[0]  # noqa: E731
    assert post("u1")[0] == 200
    assert _beat_until(s, lambda st: st["place"] == "X5")
    assert post("u10")[0] == 200                                  # Pause mid-approach
    assert s.wait_for(lambda st: st["place"] == "X9" and not st["moving"], 10.0)
    st, ans, _ = post("u1")                                       # Resume
    assert st == 200 and ans["transition"] == "u1_X9_X5" and ans["place"] == "X5"
    assert _beat_until(s, lambda st: st["place"] == "X6")
    st, ans, _ = post("move_away")                                # Move away, no stop
    assert st == 200 and ans["transition"] == "move_away_X6_X7"
    assert _beat_until(s, DONE, app=app)                          # the next bite, taken
    logged = [json.loads(x) for x in Path(s.asm.log_path).read_text().splitlines()]
    fires = [r for r in logged if r["kind"] == "fire"]
    trail = [r["transition"] for r in fires]
    i = trail.index("u10_X5_X9")
    assert trail[i:i + 3] == ["u10_X5_X9", "u1_X9_X5", "u5_X5_X6"]  # never through X0
    assert not any(r["marking"].get("X8") for r in fires)          # no stop anywhere
    assert s.asm.meal.bites_delivered == 1                        # moving away took no bite
