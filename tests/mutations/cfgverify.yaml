# Mutations of the checks that pin what runs to what was verified (docs/verification.md,
# "Before a run"; docs/configuration.md). Each is killed by the tests it names.
mutations:
  - id: emergency-label-not-derived-from-the-net
    mechanism: the emergency label is no longer checked against the signal that reaches the e-stop place from every place
    file: robobk/config/crosscheck.py
    find: |
      if roles["emergency"] is not None and roles["emergency"] != em:
    replace: |
      if roles["emergency"] is None and roles["emergency"] != em:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[e-stop made a pause]"

  - id: event-classes-only-for-faults
    mechanism: only fault events are checked against their class; a pause, release or start button may post any signal
    file: robobk/config/crosscheck.py
    find: |
      if got not in want:
    replace: |
      if got not in want and cls == "emergency":
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[hold button takes the bite]"

  - id: binding-place-rule-off
    mechanism: an action may be bound to any place (the approach in the e-stop place)
    file: robobk/config/crosscheck.py
    find: |
      if p.name not in allowed:
    replace: |
      if p.name not in allowed and name not in MOTION_ACTIONS:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[approach in the e-stop place]"

  - id: period-bound-loosened
    mechanism: the control period is bounded by 1 s instead of half of P10's e-stop bound
    file: robobk/config/crosscheck.py
    find: |
      bound = limits.estop_bound_s / 2
    replace: |
      bound = limits.estop_bound_s * 20
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[period of a second]"

  - id: invariant-check-may-be-off
    mechanism: a configuration that switches the supervisor's invariant check off is accepted
    file: robobk/config/crosscheck.py
    find: |
      if not config.check_invariants:
    replace: |
      if config.check_invariants is None:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[invariants unchecked]"

  - id: approach-direction-unbounded
    mechanism: the approach direction is not held to the verified cone (the spoon may come through the head)
    file: robobk/config/crosscheck.py
    find: |
      if ang > VERIFIED_APPROACH_CONE_DEG:
    replace: |
      if ang > 10 * VERIFIED_APPROACH_CONE_DEG:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[approach through the head]"

  - id: yaml-sexagesimal-read
    mechanism: the YAML reader accepts YAML 1.1's sexagesimal numbers (a timeout of 1:00 read as 60)
    file: petri/yamlio.py
    find: |
      if ":" in v:
    replace: |
      if ":" in v and v.startswith("-:"):
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[timeout of 1:00]"

  - id: yaml-nodes-counted-only-after-the-tree
    mechanism: the YAML reader counts values only after composing the whole node tree (a huge list takes GBs first)
    file: petri/yamlio.py
    find: |
      if self._nodes > self.max_nodes:
    replace: |
      if self._nodes > 100 * self.max_nodes:
    kills:
      - tests/robobk/test_hostile_config.py::test_a_huge_yaml_list_is_refused_before_it_is_built

  - id: spoon-geometry-not-pinned
    mechanism: a URDF whose spoon bowl differs from the verified one is accepted when its digest differs
    file: robobk/config/urdf.py
    find: |
      if digest != limits.spoon_geometry_sha256 or abs(reach * 1000 - limits.spoon_bowl_reach_mm) > 0.05:
    replace: |
      if abs(reach * 1000 - limits.spoon_bowl_reach_mm) > 50:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[a spoon bowl of 1 mm]"

  - id: model-not-bound-to-the-configuration
    mechanism: the composed model keeps the fault file's hand-written reactions instead of the configuration's mapping
    file: robobk/config/bundle.py
    find: |
      return sig.get(FAULT_PLACE_EVENTS[src[0]], "") or False
    replace: |
      return t.label
    kills:
      - "tests/robobk/test_hostile_config.py::test_the_model_checked_is_bound_to_the_configuration[u10]"
      - "tests/robobk/test_hostile_config.py::test_verify_compose_checks_the_model_the_configuration_makes[alarm]"

  - id: bundle-not-model-checked-before-a-run
    mechanism: plan_meal no longer model-checks the net and configuration it is about to run
    file: robobk/meal.py
    find: |
      verify_bundle(net, config, limits, net_file=net_file, supervisor_file=supervisor_path)
    replace: |
      pass
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[net where no next bite comes]"

  - id: head-motion-minimum-off
    mechanism: a scenario may assume a head that never moves towards the waiting spoon (the stand-off shrinks by 12 mm)
    file: robobk/config/crosscheck.py
    find: |
      if f.head_motion_mm < VERIFIED_HEAD_MOTION_MM:
    replace: |
      if f.head_motion_mm < 0:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[no head motion]"

  - id: via-not-held-to-the-joint-limits
    mechanism: the waypoint between bowl and face is not checked against the arm's joint limits
    file: robobk/config/crosscheck.py
    find: |
      if not a <= q <= b:
    replace: |
      if not a - 10 <= q <= b + 10:
    kills:
      - "tests/robobk/test_hostile_config.py::test_a_configuration_outside_what_was_verified_is_refused_before_any_motion[via beyond the joint limits]"
