# Mutations of the checks on the maker's path: the hand–eye calibration's refusals
# (docs/vision.md, "Hand–eye calibration") and the real arm's homing source (docs/build.md,
# "Bring-up"). Each is killed by the tests it names.
mutations:
  - id: handeye-one-axis-accepted
    mechanism: views whose forearm turns about one axis only go to OpenCV, which fails and returns the zero mount
    file: robobk/vision/calibration.py
    find: |
      if spread < apart:
    replace: |
      if spread < 0:
    kills:
      - "tests/robobk/test_vision_calibration.py::test_handeye_refuses_a_failed_or_ill_conditioned_solution[only joint 1 turns]"

  - id: handeye-zero-mount-accepted
    mechanism: OpenCV's failure (the identity mount) is written as a mount
    file: robobk/vision/calibration.py
    find: |
      if np.allclose(R, np.eye(3), atol=1e-12) and np.allclose(t, 0.0, atol=1e-12):
    replace: |
      if np.allclose(R, np.eye(3), atol=1e-12) and np.allclose(t, 1.0, atol=1e-12):
    kills:
      - "tests/robobk/test_vision_calibration.py::test_a_degenerate_solution_is_named"

  - id: handeye-spread-unchecked
    mechanism: a board that moved between views (a large spread of its pose) gives a mount that is written
    file: robobk/vision/calibration.py
    find: |
      if res_mm > max_mm or res_deg > max_deg:
    replace: |
      if res_mm > max_mm * 1000 or res_deg > max_deg * 1000:
    kills:
      - "tests/robobk/test_vision_calibration.py::test_handeye_refuses_a_failed_or_ill_conditioned_solution[the board moved]"

  - id: real-arm-homes-to-defaults
    mechanism: robobk run on a real port without the hardware file doctor wrote homes to zero offsets, overriding what the EEPROM holds
    file: robobk/config/options.py
    find: |
      if measured and not path:
    replace: |
      if measured and not path and False:
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[no hardware file on a real port]"

  - id: stored-home-not-compared
    mechanism: a hardware file whose home positions disagree with the board's EEPROM is used (the arm believes wrong angles after homing)
    file: robobk/hardware/doctor.py
    find: |
      if held != want:
    replace: |
      if held != want and False:
    kills:
      - "tests/firmware/test_fw_stored_home.py::test_the_plant_starts_when_the_board_and_the_file_agree"

  - id: capture-moves-unchecked
    mechanism: the capture's planned moves are not checked against the scene (the arm may be driven into the table)
    file: robobk/commands/calibrate.py
    find: |
      if d < clear:
    replace: |
      if d < -1.0:
    kills:
      - "tests/robobk/test_vision_calibration.py::test_capture_refuses_a_move_into_the_table"

  - id: jog-beyond-the-joint-limits
    mechanism: a manual jog past a joint limit is sent to the arm
    file: robobk/commands/jog.py
    find: |
      bad = np.flatnonzero((goal < lo - 1e-9) | (goal > hi + 1e-9))
    replace: |
      bad = np.flatnonzero(goal > np.inf)
    kills:
      - "tests/robobk/test_jog.py::test_jogs_move_within_the_limits_and_refuse_beyond"

  - id: wiring-diagram-off-by-one-port
    mechanism: the wiring diagram names PORTB's pins one Uno pin off (a maker wires the limits, the enable and joint 4 to the wrong headers)
    file: scripts/wiring_svg.py
    find: |
      _PORTS = {"PORTD": ("D", 0, "PD"), "PORTB": ("D", 8, "PB"), "PORTC": ("A", 0, "PC")}
    replace: |
      _PORTS = {"PORTD": ("D", 0, "PD"), "PORTB": ("D", 9, "PB"), "PORTC": ("A", 0, "PC")}
    kills:
      - "tests/firmware/test_fw_wiring.py::test_the_committed_diagram_is_what_pins_h_gives"
