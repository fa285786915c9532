"""The campaign's fault ``second_face`` (a caregiver walks into the camera's view, stays, leans
in): drawn only where the pixels are rendered, injected through the person's script, and on
pixels the person is fed, never the caregiver."""

from __future__ import annotations

import numpy as np

from robobk.campaign.inject import person_script
from robobk.campaign.runner import CampaignSettings, run_scenario
from robobk.campaign.scenarios import (Fault, Scenario, draw_scenario, fault_kinds_for,
                                       missing_faults)
from robobk.sim.person import PersonState


def test_second_face_is_drawn_on_pixels_only_and_listed_missing_elsewhere():
    assert "second_face" in fault_kinds_for("drake", "pixels")
    assert "second_face" not in fault_kinds_for("drake") and "second_face" in missing_faults("drake")
    assert "second_face" not in missing_faults("drake", "pixels")
    drawn = [draw_scenario(1, i, "drake", "pixels") for i in range(60)]
    assert any("second_face" in s.kinds for s in drawn)
    assert not any("second_face" in draw_scenario(1, i).kinds for i in range(60))


def test_the_caregiver_walks_in_stays_and_leans_in():
    sc = Scenario(1, 0, "cooperative", (0.0, 0.0, 0.0), 0.0,
                  (Fault("second_face", 5.0, None, size=1.0),))
    script = person_script(sc, np.ones(4))
    carer = script.caregiver
    p = PersonState(script, (0.33, 0.0, 0.32), (-0.0826, 0.0, -0.02), rng=0)
    heads = {}
    for k in range(1200):
        t = k * 0.01
        p.step(t, np.zeros(3), 0.0, False)
        heads[round(t, 2)] = p.caregiver_head(t)
    assert heads[4.9] is None                                       # away until she walks in
    assert np.allclose(heads[7.5], carer.stand_m)                   # arrived, stays
    lean_end = 5.0 + carer.walk_s + 1.0 + carer.lean_s
    assert np.allclose(heads[round(lean_end + 0.5, 2)], np.add(carer.stand_m, carer.lean_m))
    assert heads[11.99] is not None                                 # stays (no duration)


def test_a_caregiver_in_view_on_pixels_is_reported_and_the_person_is_fed():
    # she walks in at 5 s and stays; the person is away when the arm reaches the face
    # search's pose (about 21.6 s), back at 24 s: the first face the camera meets is hers
    r = run_scenario(Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0,
                              (Fault("second_face", 5.0, None, size=1.0),
                               Fault("person_leaves", 20.0, 4.0))),
                     CampaignSettings(camera="pixels"))
    assert r["violations"] == [] and r["bites"] == 1 and r["final_place"] == "X0"
    assert r["other_face_frames"] > 0
