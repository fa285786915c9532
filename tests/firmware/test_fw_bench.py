"""The benchmark runs and reports every quantity (its targets are judged by `make bench`)."""

from __future__ import annotations

from benchmarks.firmware import REQUIREMENTS, bench_firmware


def test_bench_reports_every_quantity():
    r = bench_firmware()
    assert len(r["step_rate_hz"]) == 4 and all(x > 0 for x in r["step_rate_hz"])
    assert 0 < r["isr_cycles"]["idle_mean"] <= r["isr_cycles"]["stepping_mean"] <= r["isr_cycles"]["stepping_max"]
    # the latencies are counted in simulated cycles (the host's load does not enter them):
    # every press of the sweep was acknowledged and measured, and both stay within the
    # firmware's bounds (the e-stop's 2 ms, H8; the abort pin's 100 us)
    sweep = r["estop_sweep"]
    assert sweep["presses"] == 8 and sweep["all_acked"], sweep
    assert 0 <= sweep["latency_us"]["min"] <= sweep["latency_us"]["max"] == r["estop_to_last_pulse_us"]
    assert r["estop_to_last_pulse_us"] <= REQUIREMENTS["estop_to_last_pulse_us_max"], sweep
    assert r["abort_to_last_pulse_us"] <= REQUIREMENTS["abort_to_last_pulse_us_max"], r
    assert r["pass"]["estop"] and r["pass"]["abort"]
    rtt = r["status_rtt"]
    # the round trip cannot beat the wire: the request and the reply must both be sent
    assert rtt["rtt_us"] > rtt["wire_us"] > 0
    assert set(r["pass"]) == {"step_rate", "estop", "abort", "status_rtt"}
    assert set(REQUIREMENTS) == {"step_rate_hz_min", "estop_to_last_pulse_us_max",
                                 "abort_to_last_pulse_us_max", "status_rtt_ratio_max"}
