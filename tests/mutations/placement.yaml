mutations:
  - id: placement-fused-point-ignored
    mechanism: the approach heads for the mouth the views placed, not the eye-spacing cue alone
    file: robobk/feeding/actions.py
    find: |
        meal.face = _replace(px["det"], position_W=tuple(float(x) for x in out.point))
    replace: |
        meal.face = px["det"]
    kills:
      - tests/robobk/test_vision_triangulate.py::test_the_face_search_places_the_mouth_from_views_along_joint_1
  - id: placement-triangulation-dropped
    mechanism: the triangulated mouth takes part in the fused placement
    file: robobk/vision/triangulate.py
    find: |
        x, C = fuse(est)
    replace: |
        x, C = fuse(est[1:] or est)
    kills:
      - tests/robobk/test_vision_triangulate.py::test_the_placer_fuses_the_triangulated_mouth_with_the_eyes_cue
  - id: placement-residual-gate
    mechanism: views that disagree (the head moved, another face) refuse the placement
    file: robobk/vision/triangulate.py
    find: |
        if out.residual_px > p.max_residual_px:
    replace: |
        if out.residual_px > 10 * p.max_residual_px:
    kills:
      - "tests/robobk/test_vision_triangulate.py::test_the_placer_refuses_what_cannot_meet_the_bound[a view moved-the views disagree]"
      - tests/robobk/test_vision_lookalike.py::test_a_picture_of_the_person_far_beside_the_face_refuses_the_placement
  - id: placement-cue-gate
    mechanism: a triangulated and an eye-spacing mouth far apart (a false face) refuse the placement
    file: robobk/vision/triangulate.py
    find: |
        ok, m = agree(est[0], mono, p.gate_sigma, direction)
    replace: |
        ok, m = True, agree(est[0], mono, p.gate_sigma, direction)[1]
    kills:
      - "tests/robobk/test_vision_triangulate.py::test_the_placer_refuses_what_cannot_meet_the_bound[a false face-the cues disagree]"
  - id: placement-geometry-gate
    mechanism: views without a baseline are refused
    file: robobk/vision/triangulate.py
    find: |
        if base < p.min_baseline_m or ang < p.min_angle_deg:
    replace: |
        if base < 0.0:
    kills:
      - "tests/robobk/test_vision_triangulate.py::test_the_placer_refuses_what_cannot_meet_the_bound[no baseline-poor geometry]"
  - id: placement-refusal-pauses
    mechanism: a placement that cannot meet the bound pauses (u10) instead of starting the approach
    file: robobk/feeding/actions.py
    find: |
        ctx.emit("u10", reason=f"mouth not placed within feeding.placement_error_mm: {out.reason}",
    replace: |
        ctx.emit("u4", reason=f"mouth not placed within feeding.placement_error_mm: {out.reason}",
    kills:
      - "tests/robobk/test_vision_triangulate.py::test_a_placement_that_cannot_meet_the_bound_pauses_before_the_approach[perception1-the cues disagree]"
  - id: placement-bound-not-in-sum
    mechanism: the pre-run stand-off check adds the placement error bound to its sum
    file: robobk/meal.py
    find: |
        + placement_error_mm / 1000.0)
    replace: |
        )
    kills:
      - "tests/safety/test_head_motion.py::test_a_stand_off_that_does_not_cover_the_head_motion_is_refused[58.0-12.0-10.0-True]"
  - id: placement-configured-bound-passed
    mechanism: every meal's pre-run check uses the configured feeding.placement_error_mm
    file: robobk/meal.py
    find: |
        check_stand_off(sc, limits, reach, src, params.placement_error_mm)
    replace: |
        check_stand_off(sc, limits, reach, src, 10.0)
    kills:
      - tests/safety/test_head_motion.py::test_the_configured_placement_error_is_in_the_pre_run_sum
