# Ground truth never decides: no runner falls back to the simulated sensor, and a real arm
# acts on its own camera (robobk/feeding/actions.py Meal, robobk/commands/run.py).
# Schema: tests/test_mutations.py.
mutations:
  - id: meal-defaults-to-the-simulated-sensor
    mechanism: a meal built without a perception is refused, never given the simulated sensor
    file: robobk/feeding/actions.py
    find: |
            raise TypeError("Meal: perception is required (robobk.vision.perception."
    replace: |
            self.perception = __import__("robobk.sim.perception", fromlist=["S"]).SimulatedPerception(); str("Meal: perception is required (robobk.vision.perception."
    kills:
      - tests/robobk/test_run_twin.py::test_a_meal_has_no_default_perception
  - id: real-arm-on-the-twins-view
    mechanism: a real arm's run without its own camera (the twin's view, the simulated sensor) is refused before the port
    file: robobk/commands/run.py
    find: |
        if real_arm and (args.no_camera or (args.camera is None and not args.no_twin)):
    replace: |
        if False:
    kills:
      - tests/robobk/test_run_twin.py::test_a_real_arm_never_acts_on_the_twins_view_or_the_simulated_sensor
  - id: mouth-ratio-falls-back-to-truth
    mechanism: a frame without pixels gives no mouth ratio (the simulator's truth never stands in for the camera)
    file: robobk/feeding/mouth.py
    find: |
        return None                  # no pixels, no mouth: the simulator's truth never stands in
    replace: |
        return (frame.truth or {}).get("mouth_open_ratio")
    kills:
      - "tests/robobk/test_mouth_open_meal.py::test_a_frame_without_pixels_gives_no_mouth_whatever_the_simulator_knows"
