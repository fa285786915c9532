"""The shield's hold (A1) and resume (A2) inputs on ``robobk serve --port sim``'s meal.

The same session ``robobk serve --port sim`` runs (the firmware in simavr behind
``SerialPlant``, a Drake twin), with the buttons pressed on the simulated board.
"""

from __future__ import annotations

from robobk.panel.assembly import assemble
from robobk.panel.session import PanelSession

WAIT = 120.0       # wall seconds: a bound that only ends a hang


def test_a1_pauses_and_a2_resumes_on_the_simulated_firmware():
    s = PanelSession.launch(lambda: assemble(plant="serial", port="sim", bites=1, camera=False))
    asm = s.asm
    try:
        assert s.state()["mode"] == "hardware"
        assert s.command("u1", timeout=WAIT)["kind"] == "fire"
        assert s.wait_for(lambda st: st["place"] in ("X1", "X2", "X3") and st["moving"], WAIT)
        board = asm.plant.sim
        board.press_button("hold")
        assert s.wait_for(lambda st: st["place"] == "X9", WAIT), s.state()
        board.press_button("hold", False)
        assert s.wait_for(lambda st: not st["moving"], WAIT)
        board.press_button("resume")           # the paused step goes on (no re-homing)
        assert s.wait_for(lambda st: st["place"] != "X9", WAIT), s.state()
        board.press_button("resume", False)
    finally:
        s.shutdown()
    fires = [(r["transition"], r["event"]["source"]) for r in asm.supervisor.log.records
             if r["kind"] == "fire"]
    assert any(t.startswith("u10_") and t.endswith("_X9") and src == "plant:hold_pressed"
               for t, src in fires), fires
    (paused,) = [t[len("u10_"):-len("_X9")] for t, src in fires if src == "plant:hold_pressed"]
    assert (f"u1_X9_{paused}", "plant:resume_pressed") in fires
    assert "u1_X9_X0" not in [t for t, _ in fires]
