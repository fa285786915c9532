# Timed verification (docs/verification.md, "Timed verification"): the bounded-response
# check on the state classes, the intervals the configuration gives, the pre-emptive stop,
# and the check of a logged meal against the bounds.
mutations:
  - id: timed-check-misses-a-finite-overshoot
    mechanism: the bounded-response check flags only a wait that can last for ever, not one that exceeds the bound by a finite time
    file: petri/tctl.py
    find: |
      if s is None or s > 0:
    replace: |
      if s is None:
    kills:
      - tests/verification/test_timed_verify.py::test_a_mutant_timeout_is_caught_with_a_timed_trace_that_replays
      - tests/petri/test_timed.py::test_bounded_response_holds_with_its_worst_case_and_fails_with_a_timed_trace

  - id: timed-timeout-without-the-control-period
    mechanism: a place timeout's latest firing leaves out the control period the timer waits for
    file: verification/timing.py
    find: |
      lft = time_value(secs) + period
    replace: |
      lft = time_value(secs)
    kills:
      - tests/verification/test_timed_verify.py::test_the_worst_cases_are_the_configured_timeouts_plus_one_period

  - id: timed-stop-not-preemptive
    mechanism: a pending stop does not pre-empt the net's other transitions in the timed model
    file: verification/timing.py
    find: |
      tpn = with_requests(tpn, s, period, preemptive=(s == emergency))
    replace: |
      tpn = with_requests(tpn, s, period, preemptive=False)
    kills:
      - tests/verification/test_timed_verify.py::test_the_worst_cases_are_the_configured_timeouts_plus_one_period

  - id: timed-log-check-never-flags
    mechanism: the check of a logged meal against the verified bounds reports no wait beyond a bound
    file: robobk/timedlog.py
    find: |
      bad.append({"from_s": start, "to_s": t, "waited_s": round(w, 6)})
    replace: |
      pass
    kills:
      - tests/verification/test_timed_verify.py::test_replay_timed_passes_a_meal_within_the_bounds_and_flags_one_beyond

  - id: shipped-approach-timeout-beyond-its-bound
    mechanism: the shipped configuration's X5 (approach) timeout is raised beyond the bound its timed property T2 allows
    file: models/supervisor.yaml
    find: 'X5: {seconds: 30.0, signal: u10}'
    replace: 'X5: {seconds: 40.0, signal: u10}'
    kills:
      - tests/verification/test_timed_verify.py::test_the_worst_cases_are_the_configured_timeouts_plus_one_period
