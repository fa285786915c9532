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

  - id: panel-origin-ignores-the-port
    mechanism: the panel's origin check compares host names only, so another port of this machine (another site) may post to it
    file: robobk/panel/security.py
    find: |
      if origin not in (f"http://{host}", f"https://{host}"):
    replace: |
      if origin.rsplit(":", 1)[0] not in (f"http://{host.rsplit(':', 1)[0]}", f"https://{host.rsplit(':', 1)[0]}"):
    kills:
      - tests/robobk/panel/test_panel_security.py::test_an_origin_on_another_port_of_this_machine_is_not_the_panel

  - id: face-mesh-score-does-not-gate-a-box
    mechanism: a BlazeFace box is a detection whatever the face mesh scores its crop
    file: robobk/vision/face.py
    find: "                if mscore < self.p.min_mesh_score:\n                    continue\n"
    replace: ""
    kills:
      - tests/robobk/test_vision_detect.py::test_a_low_face_mesh_score_is_no_detection

  - id: face-mesh-score-does-not-gate-the-tracked-crop
    mechanism: the tracked crop of the last frame is a detection whatever the face mesh scores it
    file: robobk/vision/face.py
    find: |
      if score >= self.p.min_mesh_score:
    replace: |
      if score >= 0.0:
    kills:
      - tests/robobk/test_vision_detect.py::test_a_low_face_mesh_score_is_no_detection

  - id: frame-length-byte-unchecked
    mechanism: the host's frame decoder no longer compares the frame's length byte with its decoded length
    file: robobk/hardware/frames.py
    find: "MAX_FRAME \\\n                    or frame[0] != len(frame) - FRAME_OVERHEAD:"
    replace: "MAX_FRAME:"
    kills:
      - tests/robobk/test_hardware_frames.py::test_a_frame_whose_length_byte_disagrees_is_refused_though_its_crc_holds

  - id: sim-campaign-estop-pulse-unbounded
    mechanism: the simulated firmware's campaign never finds a step pulse too late after an e-stop press
    file: robobk/campaign/sim_faults.py
    find: |
      if lat > PULSE_BOUND_S:
    replace: |
      if lat > 1000 * PULSE_BOUND_S:
    kills:
      - tests/safety/test_sim_faults_checks.py::test_a_step_pulse_after_the_bound_of_an_estop_press_is_a_violation

  - id: sim-campaign-watchdog-unchecked
    mechanism: the simulated firmware's campaign no longer checks the drivers and the pulses after a host hang
    file: robobk/campaign/sim_faults.py
    find: |
      self._check_watchdog()
    replace: |
      pass
    kills:
      - tests/safety/test_sim_faults_checks.py::test_a_host_hang_the_watchdog_did_not_stop_is_a_violation

  - id: sim-campaign-drops-the-firmware-findings
    mechanism: the campaign runner leaves the firmware-side layer's violations out of a scenario's result
    file: robobk/campaign/runner.py
    find: "        violations += layer.violations\n"
    replace: "        pass\n"
    kills:
      - tests/safety/test_sim_faults_checks.py::test_the_firmware_sides_violations_join_the_scenarios_result

  - id: run-p12-on-the-twins-mouth
    mechanism: on a real arm (robobk run) the twin judges P12 against its simulated person's mouth, not the detected one
    file: robobk/commands/run.py
    find: |
      twin.mouth_source = lambda: meal.mouth     # P12 on the twin: the detected mouth
    replace: |
      pass
    kills:
      - tests/robobk/test_run_twin.py::test_the_twin_of_a_real_arm_judges_p12_against_the_detected_mouth

  - id: firmware-disable-keeps-homed
    mechanism: the firmware's DISABLE keeps the homed mask, so a MOVE is accepted after the joints were unpowered
    file: firmware/robobk/src/command.cpp
    find: |
      homed_mask = 0;   /* unpowered joints can be moved by hand or gravity */
    replace: |
      /* unpowered joints can be moved by hand or gravity */
    kills:
      - tests/firmware/test_fw_safety.py::test_disable_leaves_position_unknown_until_homed

  # one mutation per hazard of docs/safety-case.md at least (its "Mutations" field)
  - id: p12-keep-out-halved
    mechanism: P12's keep-out sphere around the mouth shrinks to half its radius (H1)
    file: robobk/safety.py
    find: "if not d >= L.keepout_m and not ("
    replace: "if not d >= L.keepout_m / 2 and not ("
    kills:
      - tests/safety/test_safety_properties.py::test_p12_speed_near_the_face_and_the_keep_out_sphere

  - id: p12-speed-limit-doubled
    mechanism: P12 lets the spoon move at twice the near-face speed limit (H2)
    file: robobk/safety.py
    find: |
      and not speed <= L.max_speed_near_face_mps + L.speed_tol_mps:
    replace: |
      and not speed <= 2 * L.max_speed_near_face_mps + L.speed_tol_mps:
    kills:
      - tests/safety/test_safety_properties.py::test_p12_speed_near_the_face_and_the_keep_out_sphere

  - id: p10-bound-doubled
    mechanism: P10 allows the drives on in the emergency stop for twice its bound (H6)
    file: robobk/safety.py
    find: |
      if self.place == L.estop_place and s.t - self._place_since >= L.estop_bound_s:
    replace: |
      if self.place == L.estop_place and s.t - self._place_since >= 2 * L.estop_bound_s:
    kills:
      - tests/safety/test_safety_properties.py::test_p10_drives_must_be_off_in_x8_after_the_bound

  - id: u8-waits-in-the-queue
    mechanism: the e-stop event waits behind the queued events instead of pre-empting them (H8)
    file: robobk/supervisor/queue.py
    find: |
      (self._urgent if signal in self.urgent else self._normal).append(ev)
    replace: |
      self._normal.append(ev)
    kills:
      - tests/robobk/test_supervisor.py::test_u8_pre_empts_everything_queued

  - id: firmware-watchdog-at-twice-its-timeout
    mechanism: the firmware's watchdog halts the step ISR only after twice RBK_WATCHDOG_MS of silence (H5)
    file: firmware/robobk/src/safety.cpp
    find: |
      now - last_frame_ms > RBK_WATCHDOG_MS)
    replace: |
      now - last_frame_ms > 2 * RBK_WATCHDOG_MS)
    kills:
      - tests/firmware/test_fw_safety.py::test_watchdog_fires_when_the_host_goes_silent

  - id: refused-input-exits-1
    mechanism: a refused input ends with exit 1 ("a property fails") instead of 2 (bad input)
    file: robobk/cli.py
    find: "        print(f\"{name}: error: {_one_line(exc)}\", file=sys.stderr)\n        return EXIT_BAD_INPUT\n"
    replace: "        print(f\"{name}: error: {_one_line(exc)}\", file=sys.stderr)\n        return 1\n"
    kills:
      - tests/robobk/test_hostile_corpus.py::test_an_unsafe_supervisor_file_is_refused_before_the_port
