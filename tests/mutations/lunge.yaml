# A person who lunges or leans into the spoon (docs/safety-case.md, H10): P12 judges the arm's
# own motion, the Drake plant's cell halts the arm, the spoon faults reach the firmware's
# twin. Schema: tests/test_mutations.py.
mutations:
  - id: p12-keep-out-excuses-the-arm-whenever-the-head-moves
    mechanism: inside the keep-out sphere the arm closing on the mouth is excused whenever the head also comes closer, however much slower
    file: robobk/safety.py
    find: |
      (arm <= L.speed_tol_mps or arm < head):
    replace: |
      (arm <= L.speed_tol_mps or head > 0):
    kills:
      - tests/safety/test_safety_properties.py::test_p12_keep_out_is_the_arms_a_head_coming_into_a_still_spoon_breaks_nothing

  - id: p12-near-face-speed-never-the-arms
    mechanism: the near-face speed limit counts every spoon near the face as brought there by the person
    file: robobk/safety.py
    find: |
      self._near_by = "head" if head > arm and head > L.speed_tol_mps else "arm"
    replace: |
      self._near_by = "head"
    kills:
      - tests/safety/test_safety_properties.py::test_p12_near_face_speed_is_the_arms_a_head_lunging_near_a_moving_spoon_breaks_nothing

  - id: drake-cell-contact-keeps-the-drives-on
    mechanism: the Drake plant's cell reports a contact beyond the limit but does not halt the arm
    file: robobk/plants/loadcell.py
    find: |
      if self._drives:
                  self.estop()
    replace: ""
    kills:
      - tests/robobk/test_lunge.py::test_a_lunge_at_the_held_spoon_halts_on_the_contact_and_p12_blames_no_one

  - id: sim-spoon-faults-miss-the-twin
    mechanism: the campaign's spoon faults on the simulated firmware land on the wrapper, not the twin whose food and cell drive the emulated HX711
    file: robobk/campaign/inject.py
    find: |
      plant = getattr(plant, "twin", None) or plant
    replace: |
      plant = plant
    kills:
      - tests/safety/test_campaign_lunge.py::test_the_spoon_faults_on_the_simulated_firmware_go_to_its_twin
