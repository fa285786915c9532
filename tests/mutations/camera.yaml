mutations:
  - id: camera-hfov-range-unchecked
    mechanism: a camera file whose lens cannot see the face whole at 0.1 m (the seed's 6 mm lens, 25 deg) is refused when loaded
    file: robobk/vision/camera.py
    find: |
        if not lo <= cam.hfov_deg <= hi:
    replace: |
        if False:
    kills:
      - "tests/robobk/test_vision_camera_file.py::test_a_camera_file_outside_its_ranges_is_refused_naming_expected_and_found[the seed's 6 mm lens]"
  - id: camera-render-ignores-the-lens
    mechanism: the simulated camera renders the camera file's lens distortion
    file: robobk/plants/drake.py
    find: |
            image = self.cam.distort(np.array(img.data[:, :, :3], copy=True))
    replace: |
            image = np.array(img.data[:, :, :3], copy=True)
    kills:
      - tests/robobk/test_vision_camera_file.py::test_a_lens_distortion_is_rendered_and_undone_the_same_way
  - id: camera-frames-not-undistorted
    mechanism: the detectors read a distorted lens's frame through the pinhole model only after undistorting it
    file: robobk/vision/pipeline.py
    find: |
            self._pixels = (frame, self.camera.undistort(frame.image))
    replace: |
            self._pixels = (frame, frame.image)
    kills:
      - tests/robobk/test_vision_camera_file.py::test_a_lens_distortion_is_rendered_and_undone_the_same_way
  - id: placement-image-quality-gate
    mechanism: a view whose face image is too poor (a dark room, a window behind the person) refuses the placement (the arm pauses, u10)
    file: robobk/vision/triangulate.py
    find: |
            if q is not None and (q[0] < p.min_face_contrast
    replace: |
            if False and (q[0] < p.min_face_contrast
    kills:
      - "tests/robobk/test_vision_triangulate.py::test_the_placer_refuses_what_cannot_meet_the_bound[a dark image-the image is too poor: the face's contrast 8.6 grey levels]"
      - "tests/safety/test_campaign_optics.py::test_under_an_image_fault_the_mouth_is_placed_within_the_bound_or_not_at_all[sensor_noise-30.0]"
  - id: view-quality-not-measured
    mechanism: each placement view carries its face's measured image quality
    file: robobk/vision/perception.py
    find: |
            return camera_pose(q, cam, self.arm), uv, p, face_quality(self.vision.pixels(frame), face.box)
    replace: |
            return camera_pose(q, cam, self.arm), uv, p, None
    kills:
      - tests/robobk/test_vision_triangulate.py::test_a_rendered_view_carries_its_face_quality
  - id: lighting-fault-not-injected
    mechanism: the campaign's lighting fault changes the pixels the detectors read
    file: robobk/campaign/inject.py
    find: |
                frame = _with_lighting(frame, light.size)
    replace: |
                pass
    kills:
      - tests/safety/test_campaign_lighting.py::test_the_plant_layer_dims_and_backlights_the_frames_while_the_fault_lasts
  - id: head-turn-not-rendered
    mechanism: the rendered face turns with the person's head (the pixels show where the mouth the safety monitor judges is)
    file: robobk/plants/drake.py
    find: |
            if yaw:
    replace: |
            if False:
    kills:
      - tests/safety/test_campaign_head_turn.py::test_the_rendered_face_turns_with_the_head
  - id: target-shape-not-compared
    mechanism: once held, a face whose shape is not the person's (a picture over the face) never becomes the target (H7)
    file: robobk/vision/target.py
    find: |
                    if not self.same_shape(f):
    replace: |
                    if False:
    kills:
      - tests/robobk/test_vision_false_face.py::test_once_held_a_face_of_another_shape_at_the_persons_place_is_not_the_target
  - id: target-shape-border-cut-measured
    mechanism: a face cut by the image border has no shape (the mesh guesses the unseen part), so the person's own face at the end of an approach stays the target and does not move the followed shape (H7)
    file: robobk/vision/target.py
    find: |
            if pts is None or getattr(face, "eyes", None) is None or not whole_in_image(camera, pts):
    replace: |
            if pts is None or getattr(face, "eyes", None) is None:
    kills:
      - tests/robobk/test_vision_target_border.py::test_the_persons_face_cut_by_the_border_stays_the_target
  - id: view-shape-not-compared
    mechanism: a placement view reads only the face held from the search on (H7)
    file: robobk/vision/perception.py
    find: |
                if target is not None and not target.same_shape(again[0], self._side_scale(q, near_W),
    replace: |
                if False and not target.same_shape(again[0], self._side_scale(q, near_W),
    kills:
      - tests/robobk/test_vision_false_face.py::test_the_false_face_gives_no_placement_view
  - id: placement-deep-cap-dropped
    mechanism: the fused mouth is never placed more than deep_cap_sigma of the views' sigma beyond the triangulated mouth (a head turned away puts the eyes' cue deep; H1)
    file: robobk/vision/triangulate.py
    find: |
            if beyond > limit:
    replace: |
            if False:
    kills:
      - tests/robobk/test_vision_triangulate.py::test_the_fused_mouth_is_never_placed_far_beyond_the_views
  - id: bench-fail-verdict-ignored
    mechanism: a benchmark whose measured bound is not met (placement_mm FAIL) fails the run
    file: benchmarks/run.py
    find: |
                for where in failed_verdicts(res):   # a measured bound not met fails the run
    replace: |
                for where in []:
    kills:
      - tests/benchmarks/test_run.py::test_a_bound_the_measurement_does_not_meet_fails_the_run
  - id: optics-faults-not-injected
    mechanism: the campaign's defocus and sensor_noise faults change the pixels the detectors read
    file: robobk/campaign/inject.py
    find: |
                    frame = _with_optics(frame, kind, f.size)
    replace: |
                    pass
    kills:
      - tests/safety/test_campaign_optics.py::test_the_plant_layer_blurs_and_adds_noise_while_the_fault_lasts
