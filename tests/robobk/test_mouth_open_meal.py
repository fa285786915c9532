""""Open your mouth for the next bite" on the Drake arm with its camera: the person's open
mouth, rendered on the face and measured by the face mesh in the pixels, starts the approach."""

from __future__ import annotations

import json

from robobk.cli import main
from robobk.feeding.mouth import open_threshold
from robobk.supervisor.log import read_log
from robobk.sim.runner import run_meal


def test_simulate_with_the_option_delivers_a_bite_the_open_mouth_started(tmp_path, capsys):
    code = main(["simulate", "--bites", "1", "--mouth-open", "--json", "--quiet",
                 "--out", str(tmp_path)])
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["bites_delivered"] == 1 and s["final_place"] == "X0", s["why"]
    assert s["violations"] == [] and s["vision"]["faces_found"] > 0
    recs = read_log(tmp_path / "log.jsonl")
    assert recs[0]["meta"]["mouth_open"] is True and recs[0]["meta"]["camera"] is True
    fires = {r["transition"]: r for r in recs if r["kind"] == "fire"}
    u4 = fires["u4_X4_X5"]["event"]
    # the approach started on the mouth the face mesh measured open in the rendered frame
    assert u4["source"] == "action:X4" and u4["data"]["mouth"] == "open"
    assert u4["data"]["mouth_open_ratio"] > open_threshold()
    u6 = fires["u6_X6_X7"]["event"]
    # at the stand-off the camera is past the mouth: the spoon's load cell counts the bite
    # (the load fell at the mouth), never the simulated person's own bite_taken event
    assert u6["data"]["by"] == "load" and u6["data"]["bite"] == 1, u6


def test_a_person_who_never_opens_the_mouth_gets_no_approach():
    waiting = []

    def watch(sup, meal):
        gate = (sup._active.get("X4") or [None])[0]
        if gate is not None and gate.ready is not None:
            waiting.append(sup.now())           # centred: only the mouth holds the approach

    # the face is centred and placed (views along joint 1) by ~30 s; X4 then waits up to the
    # option's wait_s (60 s) for the mouth, so 40 s leaves ~10 s of waiting on a closed mouth
    r = run_meal(bites=1, person="closed_mouth", camera=True, mouth_open=True, max_sim_s=40.0,
                 progress=watch)
    s = r.summary
    assert s["final_place"] == "X4" and s["bites_delivered"] == 0 and s["violations"] == []
    assert "X5" not in s["trail"]
    assert waiting and waiting[-1] - waiting[0] >= 5.0, waiting[:1] + waiting[-1:]
    assert r.meal.face is not None                          # the face was found and centred
    assert r.plant.person.mouth_open is False


def test_a_frame_without_pixels_gives_no_mouth_whatever_the_simulator_knows():
    # ground truth never decides: with the camera's detectors, a frame that carries no image
    # (the ideal plant) gives no ratio, so the approach waits; only the simulated sensor,
    # chosen for the meal, reads the simulator's mouth
    from robobk.feeding.mouth import mouth_open_ratio
    from robobk.plants import CameraFrame
    from robobk.sim.perception import SimulatedPerception

    frame = CameraFrame(0.0, None, {"mouth_open_ratio": 0.5})
    assert mouth_open_ratio(frame) is None
    assert SimulatedPerception().mouth_open_ratio(frame) == 0.5
