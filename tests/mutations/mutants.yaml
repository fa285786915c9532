# Mutations of the safety mechanisms, each killed by the tests it names (tests/test_mutations.py;
# the schema: tests/mutations/__init__.py and docs/safety-case.md, "The mutation check").
mutations:
  - id: p13-torque-ignores-the-wrist
    mechanism: P13 judges the motor capacity of J1-J3 only, not the wrist's
    file: robobk/safety.py
    find: |
      ratio = np.abs(s.torque) / self.capacity
    replace: |
      ratio = np.abs(s.torque[:3]) / self.capacity[:3]
    kills:
      - tests/safety/test_safety_properties.py::test_p13_judges_every_joint_the_wrist_too

  - id: p13-limits-ignore-the-wrist
    mechanism: P13 judges the joint limits of J1-J3 only, not the wrist's
    file: robobk/safety.py
    find: |
      outside = ~((s.q >= self.lower - 1e-9) & (s.q <= self.upper + 1e-9))
    replace: |
      outside = ~((s.q[:3] >= self.lower[:3] - 1e-9) & (s.q[:3] <= self.upper[:3] + 1e-9))
    kills:
      - tests/safety/test_safety_properties.py::test_p13_judges_every_joint_the_wrist_too

  - id: serial-limits-at-the-ends-only
    mechanism: the serial plant checks the joint limits at a move's first and last knots only
    file: robobk/plants/serial.py
    find: |
      if not np.all(self.arm.within_limits(q)):
    replace: |
      if not np.all(self.arm.within_limits(q[[0, -1]])):
    kills:
      - tests/robobk/test_serial_plant_moves.py::test_every_knot_of_a_move_is_held_to_the_joint_limits
