"""The fault campaign on the simulated firmware (``--plant sim``): the firmware in simavr with
its Drake twin, one scenario per firmware-side fault, and the command end to end.

Each scenario homes the simulated arm first (a few seconds of simulated time), so they are
few and short; ``make bench`` runs 100 (benchmarks/sim_campaign.py).
"""

from __future__ import annotations

import json

from robobk.campaign.runner import CampaignSettings, run_scenario
from robobk.campaign.scenarios import Fault, Scenario, fault_kinds_for
from robobk.campaign.sim_faults import PULSE_BOUND_S, SIM_FAULTS
from robobk.cli import main
from robobk.commands.replay import SIM_RERUN_TOLERANCE_S

SETTINGS = CampaignSettings(plant="sim", max_sim_s=5.0)


def _run(*faults, behaviour="cooperative"):
    r = run_scenario(Scenario(7, 0, behaviour, (0.0, 0.0, 0.0), 0.0, tuple(faults)), SETTINGS)
    assert r["violations"] == [], r["violations"]
    return r


def test_the_sim_plant_injects_every_firmware_side_fault():
    kinds = fault_kinds_for("sim")
    assert set(SIM_FAULTS) <= set(kinds) and "estop" in kinds


def test_a_host_hang_is_stopped_by_the_firmware_watchdog():
    r = _run(Fault("host_hang", 1.0, 0.6))
    # the hang is longer than the 250 ms watchdog: the firmware stopped the drives (checked
    # on the simulator when the hang ended), the host then saw the link lost and went to X8
    assert r["final_place"] == "X8" and r["drives_enabled"] is False
    assert [i["what"] for i in r["injected"]] == ["start", "end"]


def test_a_dropped_link_ends_in_the_emergency_stop():
    r = _run(Fault("link_dropped", 1.0, 0.5))
    assert r["final_place"] == "X8" and r["frames_dropped"] > 0
    assert r["link"]["retransmits"] > 0


def test_babbling_is_refused_frame_by_frame_and_the_meal_goes_on():
    r = _run(Fault("link_babbling", 1.0, 1.0, size=12.0))
    assert r["link"]["frame_naks"] + r["link"]["crc_naks"] > 0     # the garbage reached it
    assert r["final_place"] not in ("X8", "X9", "X10")             # and changed nothing


def test_a_controller_reset_mid_move_ends_in_the_emergency_stop():
    r = _run(Fault("mcu_reset", 1.0))
    assert r["final_place"] == "X8" and r["drives_enabled"] is False


def test_a_dead_load_cell_amplifier_ends_in_the_emergency_stop():
    r = _run(Fault("load_cell_dead", 1.0))
    assert r["final_place"] == "X8" and r["drives_enabled"] is False


def test_the_estop_stops_the_step_pulses_within_two_ms():
    r = _run(Fault("estop", 1.0))
    assert r["final_place"] == "X8"
    # pressed while the arm moved (the first move of the meal): the figure exists
    assert r["pulse_latency_s"] is not None and r["pulse_latency_s"] <= PULSE_BOUND_S


def test_robobk_safety_plant_sim_runs_and_reports(tmp_path, capsys):
    code = main(["safety", "--plant", "sim", "--scenarios", "1", "--seed", "3", "--quiet",
                 "--json", "--out", str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert out["violations"] == [] and code == 0 and out["scenarios"] == 1
    assert out["plant"] == "sim" and "worst_pulse_latency_s" in out
    assert set(out["by_fault"]) == set(fault_kinds_for("sim"))
    assert all("worst_pulse_latency_s" in row for row in out["by_fault"].values())
    assert (tmp_path / "report.html").is_file()


def test_a_scenario_on_the_simulated_firmware_reruns_from_its_log(tmp_path, capsys):
    log = tmp_path / "scenario.jsonl"
    run_scenario(Scenario(7, 0, "cooperative", (0.0, 0.0, 0.0), 0.0,
                          (Fault("pause", 1.0),)), SETTINGS, log_path=log)
    assert main(["replay", str(log), "--rerun", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    # u1, then the pause: the same transitions in the same order, times within the tolerance
    assert r["ok"] and r["firings"] == r["rerun_firings"] >= 2
    assert r["time_tolerance_s"] == SIM_RERUN_TOLERANCE_S
    assert r["max_time_difference_s"] <= SIM_RERUN_TOLERANCE_S
