# Mutations of the runners' checks (the panel file, the order of checks before a port is
# opened, the hardware file, the evidence, resource limits): each must fail a named test.
mutations:
  - id: panel-signal-name-check
    mechanism: a panel control's signal must be a signal of the net (a misspelt one is refused)
    file: robobk/panel/config.py
    find: |
      if sig not in labels:
    replace: |
      if False:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[a misspelt signal]"
  - id: panel-stop-posts-emergency
    mechanism: the panel's Stop control posts the emergency signal
    file: robobk/panel/config.py
    find: |
      if sig != em:
    replace: |
      if False:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[Stop posts start]"
  - id: panel-no-detector-signals
    mechanism: no panel control posts a signal only the robot's detectors may post (u4, u5...)
    file: robobk/panel/config.py
    find: |
      if sig in DETECTOR_SIGNALS:
    replace: |
      if False:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[a control posts face located]"
  - id: panel-heartbeat-covers-near-face
    mechanism: the panel's heartbeat (dead-man) covers at least the places P11 judges
    file: robobk/panel/config.py
    find: |
      missing = [p for p in limits.level_places if p not in hb.places]
    replace: |
      missing = []
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[no dead-man]"
  - id: panel-heartbeat-pauses
    mechanism: the heartbeat posts the pause or the emergency signal
    file: robobk/panel/config.py
    find: |
      if hb.signal not in allowed:
    replace: |
      if False:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[heartbeat posts bite taken]"
  - id: panel-heartbeat-timeout-bound
    mechanism: the heartbeat's timeout is at most the control seat's 2 s
    file: robobk/panel/config.py
    find: |
      HEARTBEAT_MAX_S = 2.0
    replace: |
      HEARTBEAT_MAX_S = 1e12
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[dead-man never fires]"
  - id: panel-long-press-bound
    mechanism: a long press of the single switch always stops (at most 3 s)
    file: robobk/panel/config.py
    find: |
      LONG_PRESS_MAX_S = 3.0
    replace: |
      LONG_PRESS_MAX_S = 1e12
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[a long press never stops]"
  - id: panel-eye-distance-anthropometric
    mechanism: the eye spacing a caregiver may enter stays within people's interpupillary distances
    file: robobk/panel/config.py
    find: |
      EYE_DISTANCE_MM = (40.0, 80.0)
    replace: |
      EYE_DISTANCE_MM = (0.0, 200.0)
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[eye spacing beyond people's]"
  - id: serve-bites-within-max-bites
    mechanism: serve --bites is at most the panel's settings.max_bites
    file: robobk/commands/serve.py
    find: |
      if args.bites > panel.settings.max_bites:
    replace: |
      if False:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_serve_bounds_the_bites_like_simulate_and_run[11-settings.max_bites]"
  - id: serve-keeps-existing-log
    mechanism: serve --out never deletes or overwrites an existing log
    file: robobk/commands/serve.py
    find: |
      JsonlLog.check_path(log_path)
    replace: |
      log_path.unlink(missing_ok=True)
    kills:
      - "tests/robobk/test_simulate.py::test_an_existing_log_is_never_deleted_or_overwritten[refused input-serve]"
  - id: simulate-keeps-existing-log
    mechanism: simulate --out never deletes or overwrites an existing log
    file: robobk/commands/simulate.py
    find: |
      JsonlLog.check_path(log_path)
    replace: |
      log_path.unlink(missing_ok=True)
    kills:
      - "tests/robobk/test_simulate.py::test_an_existing_log_is_never_deleted_or_overwritten[refused input-simulate]"
  - id: park-within-joint-limits
    mechanism: a hardware file's park_steps must be a pose within the arm's joint limits
    file: robobk/config/options.py
    find: |
      if not (arm.lower[i] - tol[i] <= q[i] <= arm.upper[i] + tol[i]):
    replace: |
      if False:
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[park beyond the joint limits]"
      - "tests/robobk/test_hardware_plant.py::test_a_park_pose_beyond_the_joint_limits_is_refused_on_every_path[port sim]"
  - id: hardware-home-on-start
    mechanism: a hardware file may not switch homing off (the firmware moves only homed joints)
    file: robobk/config/options.py
    find: |
      if not opts.home_on_start:
    replace: |
      if False:
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[no homing]"
  - id: port-sim-no-silent-replace
    mechanism: --port sim refuses a hardware file's switch keys instead of replacing them silently
    file: robobk/config/options.py
    find: |
      if key in given and tuple(mine) != tuple(theirs):
    replace: |
      if False:
    kills:
      - "tests/robobk/test_hardware_plant.py::test_port_sim_refuses_rather_than_replaces_the_switch_keys_of_a_hardware_file[home_steps-[0, 0, 0, 0]]"
  - id: run-opens-port-after-checks
    mechanism: robobk run reads and checks every file before it opens the serial port
    file: robobk/commands/run.py
    find: "    opts = load_options(args.hardware, poses[\"home\"] if args.port == \"sim\" else None,\n"
    replace: "    from ..hardware.link import open_port as _open_port\n    if args.port != \"sim\":\n        _open_port(args.port).close()\n    opts = load_options(args.hardware, poses[\"home\"] if args.port == \"sim\" else None,\n"
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[park beyond the joint limits]"
  - id: run-log-writable-first
    mechanism: robobk run refuses an unwritable --log before the port is opened
    file: robobk/commands/run.py
    find: |
      check_writable(log_path, "--log" if args.log else "--out")
    replace: |
      pass
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[unwritable log]"
  - id: doctor-write-writable-first
    mechanism: robobk doctor refuses an unwritable --write before the port is opened
    file: robobk/commands/doctor.py
    find: |
      check_writable(out, "--write")
    replace: |
      pass
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_doctor_checks_every_file_before_the_port_is_opened[unwritable hardware file]"
  - id: doctor-answers-size-cap
    mechanism: robobk doctor reads --answers within a size cap, before the port is opened
    file: robobk/commands/doctor.py
    find: |
      MAX_ANSWERS_BYTES = 64 * 1024
    replace: |
      MAX_ANSWERS_BYTES = 64 * 1024 * 1024
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_doctor_checks_every_file_before_the_port_is_opened[answers too long]"
  - id: camera-mount-finite
    mechanism: the camera file's hand-eye mount must be finite
    file: robobk/vision/camera.py
    find: |
      if not np.isfinite(X).all():
    replace: |
      if False:
    kills:
      - "tests/firmware/test_fw_prerun_checks.py::test_run_checks_every_file_before_the_port_is_opened[NaN camera mount]"
  - id: image-pixel-budget
    mechanism: an image file's header size is checked against the pixel budget before decoding
    file: robobk/vision/imageio.py
    find: |
      if not (0 < w and 0 < h and w * h <= MAX_IMAGE_PIXELS):
    replace: |
      if not (0 < w and 0 < h):
    kills:
      - tests/robobk/test_vision_detect.py::test_read_image_checks_the_header_before_decoding
  - id: run-binds-supervisor-before-port
    mechanism: robobk run binds the supervisor once (bindings, actions) before it opens the port
    file: robobk/commands/run.py
    find: "    _dry_assemble(plan) "
    replace: "    pass "
    kills:
      - tests/firmware/test_fw_prerun_checks.py::test_run_binds_the_supervisor_before_the_port_is_opened
