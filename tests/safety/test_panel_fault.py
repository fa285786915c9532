"""The campaign's ``panel_vanished`` fault: a controlling client that falls silent near the face.

The panel's own heartbeat rule (robobk.panel.control.HeartbeatWatch, what ``robobk serve``
runs) must pause the arm (X9) once the seat's holder has been silent past the timeout while
the spoon is near the face; the campaign's ``panel`` check catches an arm that stays there.
"""

from __future__ import annotations

import pytest

from robobk.campaign.runner import run_scenario
from robobk.campaign.scenarios import Fault, Scenario, draw_scenario, fault_kinds_for
from robobk.panel.config import load_panel_config
from robobk.panel.control import HEARTBEAT_S, HeartbeatWatch


def _scenario(at_s):
    return Scenario(1, 0, "cooperative", (0.0, 0.0, 0.0), 0.001, (Fault("panel_vanished", at_s),))


@pytest.mark.parametrize("at_s", [5.0, 20.0])   # before the arm nears the face, and in X4
def test_a_vanished_client_pauses_the_arm_near_the_face(at_s):
    records: list[dict] = []
    r = run_scenario(_scenario(at_s), records=records)
    hb = load_panel_config().heartbeat
    assert r["violations"] == [], r["violations"]
    assert r["final_place"] == "X9" and r["bites"] == 0
    pauses = [x for x in records if x["kind"] == "fire"
              and x["event"]["source"] == "panel:heartbeat"]
    assert len(pauses) == 1 and pauses[0]["event"]["signal"] == hb.signal
    # X9, remembering the place the pause came from (where Resume goes on)
    (memory,) = [k for k in pauses[0]["marking"] if k != "X9"]
    assert pauses[0]["marking"] == {"X9": 1, memory: 1} and memory in {f"from_X{i}" for i in range(1, 7)}
    # it came once the client had been silent past the timeout (its last beat at most one
    # heartbeat period before it vanished), and not before
    silent, t = pauses[0]["event"]["data"]["silent_s"], pauses[0]["t"]
    assert hb.timeout_s < silent <= t - at_s + HEARTBEAT_S + 0.02
    assert t >= at_s - HEARTBEAT_S + hb.timeout_s
    assert r["injected"] == [{"t": pytest.approx(at_s, abs=0.021), "fault": "panel_vanished",
                              "what": "start"}]


def test_a_client_that_vanishes_after_the_bite_leaves_the_meal_alone():
    records: list[dict] = []
    r = run_scenario(_scenario(44.0), records=records)
    assert r["violations"] == [] and r["final_place"] == "X0" and r["bites"] == 1
    assert not [x for x in records if x["kind"] == "fire"
                and x["event"]["source"] == "panel:heartbeat"]


def test_the_panel_check_catches_an_arm_that_stays_near_the_face(monkeypatch):
    monkeypatch.setattr(HeartbeatWatch, "__call__", lambda self, sup: False)   # no rule
    r = run_scenario(_scenario(20.0))
    assert [v["check"] for v in r["violations"]] == ["panel"]
    v = r["violations"][0]
    assert v["t"] >= 20.0 - HEARTBEAT_S + 1.0 and "near the face" in v["message"]


def test_the_fault_is_drawn_on_the_drake_plant():
    assert "panel_vanished" in fault_kinds_for("drake")
    drawn = [f for i in range(200) for f in draw_scenario(3, i).faults
             if f.kind == "panel_vanished"]
    assert drawn and all(f.duration_s is None for f in drawn)
