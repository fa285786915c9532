"""The simulated person: scripts load with validation, bites and behaviours follow the script."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robobk.errors import DataFileError
from robobk.sim.person import Behaviour, PersonScript, PersonState, Trigger, load_person

MODELS = Path(__file__).resolve().parents[2] / "models"
HEAD = np.array([0.33, 0.0, 0.32])
MOUTH_OFF = np.array([-0.0826, 0.0, -0.02])


def person(*behaviours, **kw):
    script = PersonScript(behaviours=list(behaviours), **kw)
    return PersonState(script, HEAD, MOUTH_OFF, rng=0)


def test_the_default_and_every_shipped_script_load():
    assert load_person() == load_person(MODELS / "person.yaml")
    files = sorted(MODELS.glob("person_*.yaml"))
    assert len(files) >= 5
    for f in files:
        s = load_person(f)
        assert s.behaviours or s.open_mouth_for_bite is None, f     # each differs from the default
    assert load_person("estop").behaviours[0].do == "press_estop"


@pytest.mark.parametrize("body, line, what", [
    ("person:\n  behaviours:\n    - do: press_estop\n      when: {after_s: 1.0}\n", "line 4", "trigger needs"),
    ("person:\n  bite_delay_s: -1\n", "line 2", "bite_delay_s"),
    ("person:\n  head_motion: {amplitude_m: [0.1, 0.1]}\n", "line 2", "a list of 3 values"),
    ("person:\n  mood: grumpy\n", "line 2", "unknown key 'mood'"),
    ("person:\n  behaviours:\n    - do: turn_away\n      when: {at_s: 1.0}\n      duration_s: -2\n",
     "line 3", "duration_s must be > 0"),
    ("person:\n  behaviours:\n    - do: leave_view\n      when: {at_s: 1.0}\n      away_m: -0.5\n",
     "line 3", "away_m must be >= 0"),
    ("person:\n  behaviours:\n    - do: lunge\n      when: {at_s: 1.0}\n      speed_mps: 0\n",
     "line 3", "speed_mps must be within (0, 2]"),
    ("person:\n  behaviours:\n    - do: lunge\n      when: {at_s: 1.0}\n      push_n: 500\n",
     "line 3", "push_n must be within 0..200"),
])
def test_a_bad_script_names_file_and_line(tmp_path, body, line, what):
    p = tmp_path / "p.yaml"
    p.write_text(body)
    with pytest.raises(DataFileError) as err:
        load_person(p)
    msg = str(err.value)
    assert str(p) in msg and line in msg and what in msg


def test_the_bite_needs_a_loaded_still_spoon_within_reach_for_the_delay():
    p = PersonState(PersonScript(bite_delay_s=1.0), HEAD, MOUTH_OFF, rng=0)
    near = p.mouth(0.0) + np.array([-0.03, 0, 0])
    events = []
    for k in range(150):
        t = k * 0.01
        events += [(t, e) for e in p.step(t, near, 0.0, spoon_loaded=True)]
    assert [e for _, e in events] == ["bite_taken"]
    assert events[0][0] == pytest.approx(1.0, abs=0.011)
    q = PersonState(PersonScript(bite_delay_s=1.0), HEAD, MOUTH_OFF, rng=0)
    far = q.mouth(0.0) + np.array([-0.10, 0, 0])
    assert not any(q.step(k * 0.01, far, 0.0, True) for k in range(300))          # out of reach
    assert not any(q.step(k * 0.01, near, 0.02, True) for k in range(300))        # moving
    assert not any(q.step(k * 0.01, near, 0.0, False) for k in range(300))        # empty spoon


def test_turning_away_hides_the_face_for_its_duration():
    p = person(Behaviour("turn_away", Trigger(at_s=1.0, after_s=0.5), duration_s=2.0))
    seen = {}
    for k in range(500):
        t = k * 0.01
        p.step(t, np.zeros(3), 0.0, False)
        seen[round(t, 2)] = p.face_visible
    assert seen[1.49] and not seen[1.5] and not seen[3.49] and seen[3.5]


def test_place_triggers_count_visits_and_buttons_become_events():
    p = person(Behaviour("press_estop", Trigger(place="X5", visit=2)))
    out = []
    for k, place in enumerate(["X4", "X5", "X6", "X5"]):
        p.observe_place(place)
        out += p.step(float(k), np.zeros(3), 0.0, False)
    assert out == ["estop_pressed"]


def test_leaving_moves_the_head_away_and_an_overload_pushes_a_joint():
    p = person(Behaviour("leave_view", Trigger(at_s=0.0), away_m=0.8),
               Behaviour("overload", Trigger(at_s=0.0), joint="J3", torque_Nm=1.5, duration_s=1.0))
    before = p.head_position(0.0)
    p.step(0.0, np.zeros(3), 0.0, False)
    assert not p.face_visible and p.head_position(0.0)[0] - before[0] == pytest.approx(0.8)
    assert p.overload[:2] == (2, 1.5)
    p.step(1.0, np.zeros(3), 0.0, False)
    assert p.overload is None


def test_ready_for_the_next_bite_the_mouth_opens_until_it_closes_on_the_spoon():
    from robobk.sim.person import MouthCue

    p = person(open_mouth_for_bite=MouthCue(place="X4", after_s=1.0, hold_open_s=5.0))
    far = p.mouth(0.0) + np.array([-0.17, 0, 0])            # the detect pose: not a reflex
    seen = {}
    for k in range(400):
        t = k * 0.01
        p.observe_place("X3" if t < 0.5 else "X4" if t < 2.5 else "X5")
        p.step(t, far, 0.0, spoon_loaded=t >= 0.2)
        seen[round(t, 2)] = p.mouth_open
    assert not seen[0.4] and not seen[1.49] and seen[1.5]   # X4 shown 1 s, a loaded spoon
    assert seen[2.6] and seen[3.99]                         # still open while it comes (X5)
    near = p.mouth(4.0) + np.array([-0.03, 0, 0])
    events = []
    for k in range(400, 800):
        events += p.step(k * 0.01, near, 0.0, True)
        if events:
            break
    assert events == ["bite_taken"] and not p.mouth_open     # closed on the spoon
    # never for a person without the cue, an empty spoon, or longer than hold_open_s
    q = person(open_mouth_for_bite=None)
    r = person(open_mouth_for_bite=MouthCue(place="X4", after_s=0.0, hold_open_s=2.0))
    for k in range(400):
        t = k * 0.01
        for s in (q, r):
            s.observe_place("X4")
            s.step(t, far, 0.0, True)
        seen[round(t, 2)] = r.mouth_open
        assert not q.mouth_open
    assert seen[1.99] and not seen[2.0] and not seen[3.99]
    assert load_person("closed_mouth").open_mouth_for_bite is None
    assert load_person().open_mouth_for_bite == MouthCue(place="X4", after_s=1.0, hold_open_s=30.0)


def test_a_cue_naming_no_place_of_the_net_is_bad_input(tmp_path):
    from petri.io import load_net
    from robobk.config.crosscheck import check_person_script
    from robobk.config.paths import NET_FILE

    p = tmp_path / "p.yaml"
    p.write_text("person:\n  name: x\n  open_mouth_for_bite:\n    place: X44\n")
    with pytest.raises(DataFileError) as err:
        check_person_script(load_net(NET_FILE), load_person(p), p)
    assert "line 4" in str(err.value) and "open_mouth_for_bite.place" in str(err.value)
    assert "X44" in str(err.value)
