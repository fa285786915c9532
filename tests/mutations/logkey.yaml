# Mutations of the log's evidence: the keyed chain, the end of a log, the audit and the rerun
# (docs/supervisor-log.md). Each is killed by the tests it names.
mutations:
  - id: log-chain-without-the-key
    mechanism: the log's chain is a plain SHA-256 chain (no HMAC key), so anyone can re-seal an edited log
    file: robobk/supervisor/log.py
    find: |
      return hmac.new(key, prev.encode("ascii") + body, hashlib.sha256).hexdigest()
    replace: |
      return hashlib.sha256(prev.encode("ascii") + body).hexdigest()
    kills:
      - tests/robobk/test_log_key.py::test_an_edit_resealed_without_the_key_is_named_by_replay_and_audit

  - id: log-record-after-the-end-accepted
    mechanism: a record sealed after the log's end record is accepted by replay
    file: robobk/supervisor/log.py
    find: |
      if kinds and kinds[-1] == b"end":
    replace: |
      if kinds and kinds[-1] == b"end" and not raw:
    kills:
      - tests/robobk/test_log_key.py::test_a_record_sealed_after_the_end_record_is_named

  - id: audit-ignores-the-violations
    mechanism: replay --audit no longer compares the violations with the run's summary, only their counts
    file: robobk/audit.py
    find: |
      AUDITED_KEYS = ("violations", "violation_counts", "min_mouth_distance_m",
    replace: |
      AUDITED_KEYS = ("violation_counts", "min_mouth_distance_m",
    kills:
      - tests/robobk/test_log_key.py::test_the_audit_compares_the_violations_not_only_their_counts

  - id: audit-ignores-the-verdict
    mechanism: replay --audit no longer compares its verdict (pass, or the properties violated) with the run's
    file: robobk/audit.py
    find: |
      if run is not None and verdict(run) != verdict(mine):
    replace: |
      if run is None and verdict(run) != verdict(mine):
    kills:
      - tests/robobk/test_log_key.py::test_the_audit_compares_the_violations_not_only_their_counts

  - id: audit-passes-a-confirmed-failure
    mechanism: replay --audit exits 0 for a log whose trajectory confirms a violation
    file: robobk/commands/replay.py
    find: |-
      ok = res["same_as_run"] and verdict == "pass"
    replace: |-
      ok = res["same_as_run"]
    kills:
      - tests/robobk/test_log_key.py::test_the_audit_confirms_a_failure_and_never_exits_0_for_it

  - id: rerun-ignores-the-violations
    mechanism: replay --rerun no longer compares the rerun's violations with the log's
    file: robobk/commands/replay.py
    find: |
      same_v = same_violations(va, vb, tol)
    replace: |
      same_v = True
    kills:
      - tests/robobk/test_log_key.py::test_a_rerun_compares_the_violations_and_a_failure_never_exits_0

  - id: rerun-passes-a-reproduced-failure
    mechanism: replay --rerun says ok (exit 0) when the rerun reproduces the log's violations
    file: robobk/commands/replay.py
    find: |
      ok = diff is None and same_v and not vb
    replace: |
      ok = diff is None and same_v
    kills:
      - tests/robobk/test_log_key.py::test_a_rerun_compares_the_violations_and_a_failure_never_exits_0

  - id: campaign-log-without-its-verdict
    mechanism: a campaign scenario's log no longer records its violations, so a rerun of a failing one says ok
    file: robobk/campaign/runner.py
    find: |
      log.write("campaign", sup.now(), violations=violations)
    replace: |
      pass
    kills:
      - tests/safety/test_campaign_rerun.py::test_a_rerun_of_a_failing_campaign_log_reproduces_the_failure
