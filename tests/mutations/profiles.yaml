# Profiles (robobk/profiles) and the resumable pause (models/feeding.net.yaml): each check
# broken once, each killed by a fast test.
mutations:
  - id: profile-approach-over-the-governor
    mechanism: a profile's approach speed is at most the near-face governor's (under P12's limit)
    file: robobk/profiles/store.py
    find: |
        if profile.approach_speed_mm_s > gov + 1e-9:
    replace: |
        if False:
    kills:
      - "tests/robobk/test_profiles.py::test_a_profile_outside_the_envelope_is_refused_and_nothing_is_stored[approach speed]"
  - id: profile-speed-scale-over-the-verified
    mechanism: a profile's speed scale is at most the verified scenario's
    file: robobk/profiles/store.py
    find: |
        if profile.speed_scale > f.speed_scale + 1e-12:
    replace: |
        if profile.speed_scale > 1.0:
    kills:
      - "tests/robobk/test_profiles.py::test_a_profile_outside_the_envelope_is_refused_and_nothing_is_stored[speed scale]"
  - id: profile-not-applied-before-the-checks
    mechanism: the meal runs the profile's stand-off and speeds, checked by plan_meal's own checks
    file: robobk/meal.py
    find: |
        sc = apply_to_scenario(profile, sc, params)
    replace: |
        apply_to_scenario(profile, sc, params)
    kills:
      - tests/robobk/test_profiles.py::test_the_approach_speed_of_a_profile_is_the_one_the_meal_runs
  - id: profile-read-unchecked
    mechanism: a profile edited by hand is checked when it is read, like every data file
    file: robobk/profiles/store.py
    find: |
        return validate(Profile(row["name"], **{k: row[k] for k in FIELDS}), self.where(name))
    replace: |
        return Profile(row["name"], **{k: row[k] for k in FIELDS})
    kills:
      - tests/robobk/test_profiles.py::test_a_hand_edited_value_is_refused_when_it_is_read
  - id: stop-after-pause-resumes
    mechanism: a stop forgets the pause it interrupted (the release leaves only the re-homing confirmation)
    file: models/feeding.net.yaml
    find: |
        - name: u9_X8_X9_from_X5
          label: u9
          description: 'e-stop released: wait for confirmation, nothing moves (the pause in X5 is forgotten)'
          inputs: [X8, from_X5]
          outputs: [X9, from_X8]
    replace: |
        - name: u9_X8_X9_from_X5
          label: u9
          description: 'e-stop released: wait for confirmation, nothing moves (the pause in X5 is forgotten)'
          inputs: [X8, from_X5]
          outputs: [X9, from_X5]
    kills:
      - tests/verification/test_mutation_feeding.py::test_the_reference_net_satisfies_every_property
      - tests/robobk/test_feeding_net.py::test_resume_returns_to_the_paused_place_and_the_stop_only_goes_home
  - id: forced-stop-needs-one-target
    mechanism: a broken invariant forces the stop's marking (the output most u8 transitions share)
    file: robobk/supervisor/core.py
    find: |
        if best is not None and 2 * outs.count(best) > len(outs):
    replace: |
        if best is not None and len(set(outs)) == 1:
    kills:
      - tests/robobk/test_supervisor.py::test_a_marking_off_the_invariant_forces_the_emergency_and_halts
  - id: confirm-role-after-release
    mechanism: the confirmation is the label out of the hold place that the release enables (not the pause's end)
    file: robobk/config/crosscheck.py
    find: |
        and outs(t)[0][0] != hold and {p for p, _ in t.inputs} <= after}
    replace: |
        and outs(t)[0][0] != hold}
    kills:
      - tests/robobk/test_profiles.py::test_the_approach_speed_of_a_profile_is_the_one_the_meal_runs
  - id: second-stop-forces-over-a-stopped-pause
    mechanism: an e-stop in a stop that keeps a pause's memory is refused, not forced (a forced stop refuses the caregiver's release)
    file: robobk/supervisor/core.py
    find: |
        and self.marking != self.emergency_marking and not self._stopped()):
    replace: |
        and self.marking != self.emergency_marking):
    kills:
      - "tests/robobk/test_supervisor.py::test_a_second_stop_after_a_stopped_pause_keeps_the_stop_it_is_in"
