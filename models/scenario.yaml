# The feeding scenario: which files make the world, where the arm feeds, what the checks
# demand.  Read by robobk.config.scenario.load_scenario into the typed Scenario dataclass; file
# paths are relative to this file.  Lengths in millimetres, angles in degrees.
arm: arm.yaml                 # DH table, limits, drives
urdf: robobk.urdf             # the arm for Drake
scene: scene.dmd.yaml         # Drake model directives: arm, table, bowl, person (positions)
poses: poses.yaml             # named poses

# Named frames of the scene that poses and checks refer to (model::frame in the directives).
frames:
  bowl: bowl::food_surface
  mouth: person::mouth
  tool: robobk::Link_tool

feeding:
  stand_off_mm: 67.0          # spoon bowl centre this far in front of the mouth point when feeding;
                              # its tip leads by 20 mm (P12 judges the whole bowl, keep-out 20 mm)
  head_motion_mm: 12.0        # the mouth may move this far towards the waiting spoon from where
                              # the camera last saw it (a head swaying 6 mm each way): the camera
                              # loses the face ~11 cm out, so the stand-off absorbs it; robobk
                              # refuses a stand-off below keep-out + bowl reach + this
  approach_mm: 52.0           # straight-line approach from this far out, spoon level (the start
                              # stays 110 mm from the mouth)
  approach_direction: [-1.0, 0.0, 0.0]   # from the mouth towards the waiting spoon (world)
  pitch_deg: 0.0              # spoon level on the approach
  elbow: up
  linear_speed_mm_s: 30.0     # reduced speed near the face
  linear_accel_mm_s2: 60.0
  speed_scale: 0.5            # fraction of the steppers' joint speed/accel for free moves

checks:
  fk_configurations: 10000    # DH vs Drake FK agreement
  fk_tolerance_mm: 2.5        # the tool's lateral offset is 1.68 mm by construction
  collision_clearance_mm: 1.0 # smallest allowed distance between non-adjacent geometries
  trajectory_samples: 60      # collision/torque samples per move
  workspace_margin_mm: 15.0   # bowl and mouth must be this far inside the reach
  payload_N: 0.1              # spoon + food weight for the torque margins along trajectories
  drives_off_factor: 1.5      # with the drives off, detent + brake must hold this many times the gravity torque
