"""The startup benchmark's verdicts: a target is met or not by the medians it was given."""

from __future__ import annotations

from benchmarks import startup


def spread(x):
    return {"median": x, "min": x, "max": x, "runs": 1}


def result(help_wall, feeding_wall, ours_wall, vp_wall):
    mcc = {"case": "Net-A", "states": 10, "edges": 20, "verifypn_states": 10,
           "wall": spread(ours_wall), "cpu": spread(ours_wall), "vp_wall": spread(vp_wall),
           "vp_cpu": spread(vp_wall), "over_verifypn_wall": ours_wall - vp_wall,
           "over_verifypn_cpu": ours_wall - vp_wall}
    return {"repeats": 1, "load": (1.0, 1.0), "verifypn": "verifypn 4.4.2",
            "rows": [{"case": "help", "wall": spread(help_wall), "cpu": spread(help_wall)},
                     {"case": "check feeding", "wall": spread(feeding_wall), "cpu": spread(feeding_wall)},
                     mcc],
            "threshold": {"compiled_startup_cpu": 1.0, "compiled_check_cpu": spread(1.1),
                          "plain_check_cpu": spread(0.1), "plain_rate": 2e5,
                          "break_even_states": 2e5, "rates": []},
            "plain_max_states": 60000, "instructions": {"Net-A": {"ours": 300.0, "verifypn": 30.0}},
            "first_run": {"net": "philosophers(11)", "states": 177147, "first_wall": spread(30.0),
                          "first_cpu": spread(9.0), "cached_wall": spread(2.0), "cached_cpu": spread(1.5)},
            "targets": startup.TARGETS, "seconds": 1.0, "quick": False}


def test_targets_met_and_missed():
    good = startup.to_markdown(result(0.1, 0.1, 0.15, 0.1))
    assert "NOT met" not in good and good.count(": 0.100 s, met") == 2
    bad = startup.to_markdown(result(0.3, 0.2, 0.5, 0.1))
    assert bad.count("NOT met") == 4  # help, check, and the MCC excess in wall and CPU time
    assert "+0.400 s on Net-A" in bad and "10.0×" in bad


def test_state_count_read_from_verifypn():
    out = "STATE_SPACE STATES 6144 TECHNIQUES EXPLICIT\nSTATE_SPACE TRANSITIONS -1 TECHNIQUES"
    assert startup._states_verifypn(out) == 6144
    assert startup._states_verifypn("no answer") is None
