"""Per-person profiles in SQLite: the CLI, the envelope check before motion, the meal history."""

from __future__ import annotations

import json
import sqlite3

import pytest

from robobk.cli import main
from robobk.profiles import Profile, ProfileStore


def cli(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def db(tmp_path):
    return str(tmp_path / "profiles.sqlite")


def test_profile_add_list_show_set_remove_round_trip(capsys, db):
    code, out, err = cli(capsys, "profile", "add", "ann", "--bites", "2", "--stand-off-mm", "70",
                         "--approach-speed-mm-s", "25", "--voice", "on", "--scan-s", "2",
                         "--db", db)
    assert code == 0, err
    code, out, _ = cli(capsys, "profile", "list", "--db", db)
    assert code == 0 and out.startswith("ann") and "bites=2" in out and "voice=on" in out
    code, out, _ = cli(capsys, "profile", "show", "ann", "--json", "--db", db)
    shown = json.loads(out)
    assert shown["settings"] == {"bites": 2, "stand_off_mm": 70.0, "approach_speed_mm_s": 25.0,
                                 "voice": True, "scan_s": 2.0}
    assert shown["meals"] == []
    assert cli(capsys, "profile", "set", "ann", "--bites", "4", "--clear", "voice",
               "--db", db)[0] == 0
    p = ProfileStore(db).get("ann")
    assert (p.bites, p.voice, p.stand_off_mm) == (4, None, 70.0)
    # a second "add" of the same name is refused: set changes one
    code, _, err = cli(capsys, "profile", "add", "ann", "--db", db)
    assert code == 2 and "a new profile's name" in err
    assert cli(capsys, "profile", "remove", "ann", "--db", db)[0] == 0
    code, _, err = cli(capsys, "profile", "show", "ann", "--db", db)
    assert code == 2 and "no such profile" in err


@pytest.mark.parametrize("flags, words", [
    (["--stand-off-mm", "40"], "stand-off beyond P12's keep-out"),
    (["--approach-speed-mm-s", "45"], "near-face governor's 30 mm/s"),
    (["--speed-scale", "0.9"], "verified feeding.speed_scale"),
    (["--bites", "0"], "within 1..1000"),
    (["--long-press-s", "5"], "at most 3"),
    (["--eye-distance-mm", "90"], "at most 80"),
], ids=["stand-off", "approach speed", "speed scale", "bites", "long press", "eye spacing"])
def test_a_profile_outside_the_envelope_is_refused_and_nothing_is_stored(capsys, db, flags, words):
    cli(capsys, "profile", "add", "keep", "--db", db)          # the database exists
    code, out, err = cli(capsys, "profile", "add", "bob", *flags, "--db", db)
    assert code == 2, err
    assert words in err and "profile 'bob'" in err and "Traceback" not in err
    assert ProfileStore(db).names() == ["keep"]


def _hand_edit(db, name, **cols):
    """What a person may do with any SQLite tool: the checks must catch it when read."""
    con = sqlite3.connect(db)
    for k, v in cols.items():
        con.execute(f"UPDATE profiles SET {k} = ? WHERE name = ?", (v, name))
    con.commit()
    con.close()


def test_a_hand_edited_value_is_refused_when_it_is_read(db):
    from robobk.errors import DataFileError

    ProfileStore(db).add(Profile("fay", bites=3, voice=True))
    for col, bad, words in (("bites", 5000, "within 1..1000"), ("voice", 7, "true or false"),
                            ("scan_s", "fast", "a number")):
        _hand_edit(db, "fay", **{col: bad})
        with pytest.raises(DataFileError, match=words) as e:
            ProfileStore(db).get("fay")
        assert f"column {col}" in str(e.value) and "profile 'fay'" in str(e.value)
        _hand_edit(db, "fay", bites=3, voice=1, scan_s=None)


def test_a_hand_edited_profile_outside_the_envelope_stops_simulate_and_run_before_motion(
        capsys, db, tmp_path):
    ProfileStore(db).add(Profile("cara", bites=1, stand_off_mm=70.0))
    _hand_edit(db, "cara", stand_off_mm=30.0)                    # inside P12's keep-out
    out = tmp_path / "sim"
    code, _, err = cli(capsys, "simulate", "--profile", "cara", "--profiles", db, "--no-camera",
                       "--out", str(out), "--quiet")
    assert code == 2 and "profile 'cara'" in err and "stand_off_mm" in err and "30 mm" in err
    assert not out.exists()                                     # nothing ran, nothing written
    # robobk run refuses it before it opens the port (the firmware in simavr is never started)
    code, _, err = cli(capsys, "run", "--port", "sim", "--profile", "cara", "--profiles", db,
                       "--out", str(tmp_path / "run"), "--quiet")
    assert code == 2 and "profile 'cara'" in err and "opening" not in err
    _hand_edit(db, "cara", stand_off_mm=70.0, bites=5000)       # a count no meal allows
    code, _, err = cli(capsys, "simulate", "--profile", "cara", "--profiles", db, "--no-camera",
                       "--out", str(out), "--quiet")
    assert code == 2 and "column bites" in err and "5000" in err
    code, _, err = cli(capsys, "simulate", "--profile", "nobody", "--profiles", db, "--quiet")
    assert code == 2 and "no such profile" in err and "cara" in err


def test_simulate_uses_the_profiles_bites_and_writes_the_meal_to_its_history(capsys, db, tmp_path):
    ProfileStore(db).add(Profile("dev", bites=2, approach_speed_mm_s=20.0))
    out = tmp_path / "sim"
    # a short run (0.5 s of plant time) on the simulated sensor: the meal is the profile's
    code, _, err = cli(capsys, "simulate", "--profile", "dev", "--profiles", db, "--no-camera",
                       "--max-time", "0.5", "--out", str(out), "--quiet")
    assert code == 1, err                       # not every bite delivered in 0.5 s: not ok
    summary = json.loads((out / "summary.json").read_text())
    assert summary["bites_requested"] == 2
    start = json.loads((out / "log.jsonl").read_text().splitlines()[0])
    assert start["meta"]["profile"] == {"name": "dev", "bites": 2, "approach_speed_mm_s": 20.0}
    (meal,) = ProfileStore(db).meals("dev")
    assert meal["command"] == "simulate" and meal["bites_requested"] == 2
    assert meal["bites_delivered"] == 0 and meal["log"] == str(out / "log.jsonl")


def test_the_approach_speed_of_a_profile_is_the_one_the_meal_runs(db):
    from robobk.meal import plan_meal

    ProfileStore(db).add(Profile("eve", stand_off_mm=72.0, approach_speed_mm_s=20.0,
                                 speed_scale=0.4))
    p = ProfileStore(db).get("eve")
    f = plan_meal(1, profile=p).scenario.feeding
    assert (f.stand_off_mm, f.linear_speed_mm_s, f.speed_scale) == (72.0, 20.0, 0.4)


def test_serve_refuses_a_profile_the_panel_does_not_allow_before_it_binds(capsys, db, tmp_path):
    # 42 mm is a possible eye spacing (40-80) but outside the shipped panel's 45-80 mm
    ProfileStore(db).add(Profile("gus", eye_distance_mm=42.0, long_press_s=1.5))
    code, out, err = cli(capsys, "serve", "--sim", "--plant", "ideal", "--http-port", "0",
                         "--profile", "gus", "--profiles", db, "--out", str(tmp_path / "s"))
    assert code == 2 and "column eye_distance_mm" in err and "45 to 80 mm" in err
    assert "open http" not in out and not (tmp_path / "s").exists()
    from robobk.panel.config import load_panel_config
    from robobk.profiles.store import panel_config_for

    ok = panel_config_for(Profile("gus", long_press_s=1.5, scan_s=2.0), load_panel_config())
    assert (ok.single_switch.long_press_s, ok.single_switch.scan_s) == (1.5, 2.0)
