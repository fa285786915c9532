"""The campaign's person faults ``head_lunge`` and ``head_lean``, and the spoon faults on the
simulated firmware: what the injector makes of them (the scenarios themselves run in
tests/safety/test_person_behaviours.py, tests/safety/test_campaign_sim.py and the campaign)."""

from __future__ import annotations

import numpy as np

from robobk.campaign.inject import LUNGE_SPEED_MPS, LUNGE_WITHIN_M, _spoon_fault, person_script
from robobk.campaign.scenarios import Fault, Scenario, draw_scenario, fault_kinds_for
from robobk.plants.loadcell import SimulatedCell

CAPACITY = np.array([2.16, 1.26, 2.475, 0.04])


def test_a_lunge_and_a_lean_become_the_persons_lunge_at_a_spoon_in_reach():
    sc = Scenario(1, 3, "cooperative", (0.0, 0.0, 0.0), 0.0,
                  (Fault("head_lunge", 5.0, 1.0, size=30.0), Fault("head_lean", 9.0, 3.0, size=2.0)))
    lunge, lean = person_script(sc, CAPACITY).behaviours
    assert (lunge.do, lunge.push_n, lunge.duration_s) == ("lunge", 30.0, 1.0)
    assert lunge.when.at_s == 5.0 and lunge.when.spoon_within_m == LUNGE_WITHIN_M
    lo, hi = LUNGE_SPEED_MPS["head_lunge"]
    assert lo <= lunge.speed_mps <= hi
    lo, hi = LUNGE_SPEED_MPS["head_lean"]
    assert lo <= lean.speed_mps <= hi and lean.push_n == 2.0
    # a shrunk scenario (the lean removed) keeps the lunge as it was
    assert person_script(sc.with_faults(sc.faults[:1]), CAPACITY).behaviours == [lunge]


def test_both_plants_inject_the_lunge_and_the_spoon_faults_and_the_draw_can_be_narrowed():
    for plant in ("drake", "sim"):
        kinds = fault_kinds_for(plant)
        assert {"head_lunge", "head_lean", "spoon_empty", "food_falls"} <= set(kinds)
    only = ("head_lunge", "spoon_empty")
    for i in range(20):
        assert set(draw_scenario(1, i, "sim", only=only).kinds) <= set(only)


class _Twin:
    """The Drake twin's spoon as the injector sees it (its food and its cell)."""

    def __init__(self):
        self.empty_scoops, self.drop_food, self.cell = 0, False, SimulatedCell()


class _Serial:
    """A serial plant with its twin (the firmware's side is not under test)."""

    def __init__(self):
        self.twin = _Twin()


def test_the_spoon_faults_on_the_simulated_firmware_go_to_its_twin():
    s = _Serial()
    _spoon_fault(s, Fault("spoon_empty", 1.0, size=2.0), 1.0, True)
    _spoon_fault(s, Fault("food_falls", 1.0), 1.0, True)
    _spoon_fault(s, Fault("load_cell_drift", 2.0, 5.0, size=0.1), 2.0, True)
    assert s.twin.empty_scoops == 2 and s.twin.drop_food
    assert s.twin.cell.drift_n_per_s == 0.1 and s.twin.cell.drift_from_s == 2.0
    assert not hasattr(s, "empty_scoops")


def test_a_fault_kind_the_plant_does_not_inject_is_refused_before_anything_runs(tmp_path, capsys):
    from robobk.cli import main

    for bad in ("nope", "head_lunge,host_hang", ","):
        code = main(["safety", "--faults", bad, "--scenarios", "1", "--out", str(tmp_path)])
        err = capsys.readouterr().err
        assert code == 2 and "--faults: expected fault kinds the drake plant injects" in err, err
        assert "Traceback" not in err
    assert not (tmp_path / "summary.json").exists()
