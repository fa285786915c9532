# Mutations of the web panel's safety and hostile-client checks (robobk/panel): each must
# fail the named, fast test.
mutations:
  - id: panel-switch-releases-stop
    mechanism: a control offered in the latched stop (X8) must be the caregiver's (never the person's switch)
    file: robobk/panel/config.py
    find: |
      if c.id == cfg.stop_control or c.caregiver:
    replace: |
      if True:
    kills:
      - "tests/robobk/panel/test_panel_units.py::test_a_panel_file_that_weakens_safety_is_refused_before_anything_runs[the switch may release the stop]"
  - id: panel-release-needs-confirmation
    mechanism: the API posts a caregiver's signal (u9, leaving the latched stop) only with a confirmation (confirm true)
    file: robobk/panel/app.py
    find: |
      if sig in cfg.caregiver_signals and data.get("confirm") is not True:
    replace: |
      if False:
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_the_caregivers_release_needs_a_confirmation
  - id: panel-state-hides-the-controller
    mechanism: the published state says whether the seat is held, never the holder's id (its credential)
    file: robobk/panel/session.py
    find: '"controlled": self.seat.current() is not None,'
    replace: '"controlled": self.seat.current(),'
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_no_client_sees_another_clients_id_nor_acts_with_a_guessable_one
  - id: panel-guessable-id-holds-no-seat
    mechanism: a client id shorter than 16 characters ("api", none) can Stop but never command or beat
    file: robobk/panel/app.py
    find: |
      if client is None or len(client) < MIN_CLIENT_ID:
    replace: |
      if client is None:
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_no_client_sees_another_clients_id_nor_acts_with_a_guessable_one
  - id: panel-released-seat-pauses
    mechanism: a control seat let go while the spoon is near the face pauses the arm (nobody watches)
    file: robobk/panel/control.py
    find: |
      if self.seat.released and sup.enabled_for(hb.signal):
    replace: |
      if False:
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_a_seat_let_go_near_the_face_pauses_the_arm
  - id: panel-body-limit-while-reading
    mechanism: a request body is refused (413) as soon as it passes 16 KB, before it is buffered
    file: robobk/panel/app.py
    find: |
      if size > MAX_BODY:
    replace: |
      if False:
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_an_oversized_body_is_refused_while_it_is_read
  - id: panel-gate-keeps-the-newest
    mechanism: over the connection bound the oldest HTTP connection is closed, never the newest (a Stop)
    file: robobk/panel/gate.py
    find: |
      if t is not transport and self._is_http(t, p)), None)
    replace: |
      if self._is_http(t, p) and False), None)
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_the_gate_keeps_the_newest_connection_and_closes_slow_ones
  - id: panel-gate-closes-slow-clients
    mechanism: an HTTP connection that completes no request within slow_client_s is closed
    file: robobk/panel/gate.py
    find: |
      if self._is_http(t, p) and not _answering(p) and now - stamp > self.limits.slow_client_s:
    replace: |
      if False:
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_the_gate_keeps_the_newest_connection_and_closes_slow_ones
  - id: panel-gate-streams-share-the-half
    mechanism: camera streams count with the websockets against half the connection bound (HTTP, a Stop, keeps the other half)
    file: robobk/panel/gate.py
    find: |
      return self.websockets + self.streams < max(1, self.max_open // 2)
    replace: |
      return self.websockets < max(1, self.max_open // 2)
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_camera_streams_share_the_websockets_half_and_never_keep_a_stop_out
  - id: panel-gate-streams-are-not-slow-clients
    mechanism: a connection receiving its answer (a camera stream) is not swept as a slow client
    file: robobk/panel/gate.py
    find: |
      return bool(cycle is not None and cycle.response_started and not cycle.response_complete)
    replace: |
      return False
    kills:
      - tests/robobk/panel/test_panel_hostile.py::test_camera_streams_share_the_websockets_half_and_never_keep_a_stop_out
  - id: panel-pairing-code-once
    mechanism: a pairing code is exchanged for the cookie once; after each use and after 5 wrong tries a new one replaces it
    file: robobk/panel/pairing.py
    find: |
      if self._tries >= MAX_TRIES:
    replace: |
      if False:
    kills:
      - tests/robobk/panel/test_panel_units.py::test_a_pairing_code_works_once_and_a_guesser_gets_few_tries
  - id: panel-token-file-owner-only
    mechanism: the kept pairing token is readable by its owner only
    file: robobk/panel/pairing.py
    find: |
      os.chmod(path, 0o600)
    replace: |
      os.chmod(path, 0o644)
    kills:
      - tests/robobk/panel/test_panel_units.py::test_a_pairing_code_works_once_and_a_guesser_gets_few_tries
  - id: panel-camera-no-stale-faces
    mechanism: the camera view draws a frame's detections only over that frame (its number and time), never an older frame's
    file: robobk/panel/camera.py
    find: |
      mine = det is not None and det.seq == seq and det.time == frame.time
    replace: |
      mine = det is not None
    kills:
      - tests/robobk/panel/test_panel_camera.py::test_the_overlay_of_frame_n_uses_only_frame_ns_detections
  - id: panel-camera-takes-vision-of-another-frame
    mechanism: the panel takes the actions' detections for a frame only when vision looked at that frame (its time)
    file: robobk/panel/camera.py
    find: |
      if frame is None or looked is None or looked.time != frame.time:
    replace: |
      if frame is None or looked is None:
    kills:
      - tests/robobk/panel/test_panel_camera.py::test_the_food_region_is_drawn_from_the_food_detector_of_that_frame
