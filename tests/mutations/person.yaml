# The target-face rule (robobk/vision/target.py) and the pause it raises; see
# docs/vision.md "Which face is the person". Schema: tests/test_mutations.py.
mutations:
  - id: person-target-rule-removed
    mechanism: only the target's face (the one in the seat, then followed) reaches the temporal filter
    file: robobk/vision/pipeline.py
    find: |
            chosen = self.target.choose(self.last_faces, q, frame.time)
    replace: |
            self.target.choose(self.last_faces, q, frame.time)
    kills:
      - tests/robobk/test_vision_person.py::test_the_person_lost_with_the_caregiver_in_view_pauses_and_is_never_replaced
  - id: person-seat-region-ignored
    mechanism: a face outside the seat region never becomes the target
    file: robobk/vision/target.py
    find: |
            if p is None or not self.in_seat(p):
    replace: |
            if p is None:
    kills:
      - tests/robobk/test_vision_person.py::test_without_a_face_in_the_seat_there_is_no_target
  - id: person-target-switches
    mechanism: once held, the target is the same face (within match_m of its last placement), never another face in the seat
    file: robobk/vision/target.py
    find: |
                if d > self.p.match_m:
    replace: |
                if d > self.p.seat_radius_m:
    kills:
      - tests/robobk/test_vision_person.py::test_the_target_is_the_face_in_the_seat_held_and_never_another
      - tests/robobk/test_vision_lookalike.py::test_a_face_of_the_persons_own_shape_beside_the_seat_is_never_the_target
  - id: person-lost-alarm-removed
    mechanism: the person lost while another face is in view raises the alarm
    file: robobk/vision/target.py
    find: |
            if self.held and self.others and self._lost(q, now):
    replace: |
            if False:
    kills:
      - tests/robobk/test_vision_person.py::test_the_target_is_the_face_in_the_seat_held_and_never_another
  - id: person-alarm-does-not-pause
    mechanism: the face search pauses (u10, with the reason) on the target alarm
    file: robobk/feeding/actions.py
    find: |
      alarm = getattr(meal.perception, "target_alarm", None)
    replace: |
      alarm = None
    kills:
      - tests/robobk/test_vision_person.py::test_the_search_pauses_with_the_reason_when_the_person_is_lost_beside_another_face
  - id: lookalike-not-injected
    mechanism: the campaign's lookalike_face draws the person's own face, as the camera sees it, into the frames the detectors read (H7)
    file: robobk/campaign/inject.py
    find: |
                frame = with_lookalike_face(frame, twin.size)
    replace: |
                pass
    kills:
      - tests/robobk/test_vision_lookalike.py::test_the_plant_layer_draws_the_lookalike_while_the_fault_lasts_on_pixels_only
