"""A head that moves towards the waiting spoon: the stand-off absorbs it (P12).

The camera on the forearm loses the face in the last centimetres of the approach, so
while the spoon waits in X6 nothing the robot perceives says where the mouth is; the
stand-off must cover how far the head can move towards the spoon from where the camera
last saw it (``feeding.head_motion_mm``), and a stand-off that does not is refused
before anything moves.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from robobk.campaign.runner import run_scenario
from robobk.campaign.scenarios import draw_scenario
from robobk.config.scenario import default_scenario
from robobk.errors import DataFileError
from robobk.meal import check_stand_off, plan_meal
from robobk.safety import load_safety_limits


def test_a_head_swaying_towards_the_held_spoon_stays_out_of_the_keep_out():
    # scenario 443 of seed 1, shrunk to its person alone: a head swaying 5.5 mm per axis
    # that the camera last saw at the far end of its sway, then came ~11 mm closer while
    # the spoon waited; with a 50 mm stand-off the bowl came 19.4 mm from the mouth
    sc = draw_scenario(1, 443).with_faults(())
    assert sc.behaviour == "moving" and sc.sway_m >= 0.005
    r = run_scenario(sc)
    keepout = load_safety_limits().keepout_m
    assert r["violations"] == [], r["violations"]
    # the spoon did wait in front of the mouth, and the person took the bite from it
    assert r["bites"] == 1 and r["final_place"] == "X0"
    assert keepout < r["min_mouth_distance_m"] < 0.06


def test_the_configured_stand_off_covers_keep_out_bowl_and_head_motion():
    plan = plan_meal(1)
    f, lim = plan.scenario.feeding, plan.limits
    assert f.head_motion_mm >= 2 * 5.5          # the campaign's largest sway, both ways
    assert f.stand_off_mm / 1000 > (lim.keepout_m + plan.spoon_reach_m + f.head_motion_mm / 1000
                                    + plan.params.placement_error_mm / 1000)


@pytest.mark.parametrize("stand_off_mm, head_motion_mm, placement_mm, refused", [
    (50.0, 0.0, 0.0, False),   # a head that never moves, a mouth placed exactly: the reach suffices
    (50.0, 12.0, 0.0, True),   # the seed's stand-off: the head's 12 mm bring the bowl inside
    (55.0, 12.0, 0.0, True),
    (58.0, 12.0, 0.0, False),
    (58.0, 12.0, 10.0, True),  # ... and the placed mouth's error takes what was left
    (67.0, 12.0, 10.0, False),
])
def test_a_stand_off_that_does_not_cover_the_head_motion_is_refused(stand_off_mm, head_motion_mm,
                                                                     placement_mm, refused):
    sc = default_scenario()
    sc = replace(sc, feeding=replace(sc.feeding, stand_off_mm=stand_off_mm,
                                     head_motion_mm=head_motion_mm))
    reach = plan_meal(1).spoon_reach_m
    if refused:
        with pytest.raises(DataFileError) as exc:
            check_stand_off(sc, load_safety_limits(), reach, placement_error_mm=placement_mm)
        assert "feeding.stand_off_mm" in str(exc.value) and "head_motion_mm" in str(exc.value)
        assert "feeding.placement_error_mm" in str(exc.value)
    else:
        check_stand_off(sc, load_safety_limits(), reach, placement_error_mm=placement_mm)


def test_the_configured_placement_error_is_in_the_pre_run_sum(tmp_path):
    # the stand-off of models/scenario.yaml covers the configured bound; a larger bound (a
    # placement measured worse) refuses the same stand-off before anything moves
    plan = plan_meal(1)
    f = plan.scenario.feeding
    need = 1000 * (plan.limits.keepout_m + plan.spoon_reach_m) + f.head_motion_mm
    assert need < f.stand_off_mm <= need + plan.params.placement_error_mm + 2.0
    from robobk.config.paths import SUPERVISOR_FILE

    import re

    text = SUPERVISOR_FILE.read_text()
    worse = tmp_path / "supervisor.yaml"
    worse.write_text(re.sub(r"placement_error_mm: [0-9.]+", "placement_error_mm: 20.0", text, count=1))
    with pytest.raises(DataFileError) as exc:
        plan_meal(1, supervisor_path=worse)
    assert "feeding.stand_off_mm" in str(exc.value) and "placement_error_mm (" not in str(exc.value)
    assert "20 mm, feeding.placement_error_mm" in str(exc.value)
