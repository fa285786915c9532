# SerialPlant's segmenting of a governed move (docs/firmware.md, "Governed moves on the
# firmware"): each MOVE's cruise cap keeps the spoon under the trajectory's own speed.
mutations:
  - id: segment-caps-ignore-the-spoon
    mechanism: a MOVE's cruise cap bounds only the motors' step speed, not the spoon's speed along the firmware's chord
    file: robobk/plants/serial_moves.py
    find: |
                cap = min(cap, float(pick(spoon_v[sel])) / per_step)
    replace: |
                cap = cap
    kills:
      - tests/robobk/test_serial_plant_moves.py::test_the_firmware_cruise_of_a_governed_move_stays_under_the_governed_speed[retract]

