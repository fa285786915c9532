# How the supervisor runs the feeding net (read by robobk.supervisor.load_config).
# The net itself (places, transitions, the X1/X4 search timeouts) is models/feeding.net.yaml.
supervisor:
  emergency_label: u8          # pre-empts every queued event; forced when an invariant breaks
  period_s: 0.02               # control period (plant time per supervisor step; the Drake plant steps at 50 Hz)
  check_invariants: true
  # plant event -> net signal (these are the defaults; "" ignores an event)
  event_signals:
    estop_pressed: u8
    stall: u8
    limit: u8
    collision: u8
    link_lost: u8
    camera_lost: u8
    safety_violation: u8
    fault: u8                    # the controller latched an alarm
    pause_requested: u10
    estop_released: u9
    start_requested: u1
    hold_pressed: u10            # the CNC shield's hold input (A1): pause (X1-X6 -> X9)
    resume_pressed: u1           # its resume input (A2): confirm in X9 (-> X0), start in X0
  # place timeouts beyond the net's own (place -> seconds, signal)
  timeouts:
    X6: {seconds: 30.0, signal: u6}     # the person did not take the bite: retract anyway
    X10: {seconds: 60.0, signal: u10}   # nobody came back: stop the meal
    X4: {seconds: 30.0, signal: u11}    # the net's 20 s plus the placement's views along joint 1
                                        # (about 5 s, again on a retry: docs/vision.md)
    # Motion places: a move the plant rejected or that never ends (a stall the plant does not
    # report, a lost reply) would leave the place waiting for ever.  Each bound is several
    # times what the place takes in a simulated meal at speed_scale 0.5 (X2 1.5 s, X3 3 s per
    # scoop with up to 2 retries, X5 6.8 s, X7 2.5 s); a slower speed_scale needs longer bounds.
    # X2/X3/X5 pause (u10 -> X9: motion held, drives on, a person confirms; the same place a
    # pause request leads to).  X7 has no pause arc: its u10 means "meal over -> X0", which would
    # park, i.e. start another move after one that did not finish; so X7 stops (u8 -> X8).
    X2: {seconds: 10.0, signal: u10}
    X3: {seconds: 30.0, signal: u10}
    X5: {seconds: 30.0, signal: u10}
    X7: {seconds: 20.0, signal: u8}

feeding:
  ibvs_gain_rad_per_px: 0.0025 # J1 (and J2 unless set below). The seed used 0.001 per px
                               # (f = 1411 px); with the camera of models/camera.yaml (f = 320 px)
                               # a J1 degree moves the face 5.5 px (3.2 mrad a px): 0.0025 takes
                               # 0.8 of the error a step, settling in two steps without overshoot
  ibvs_gain_j2_rad_per_px: 0.003  # J2 moves the camera as well as turning it: 4.2-5.2 px a
                               # degree (3.3-4.2 mrad a px) at the face's 0.2-0.3 m; 0.7-0.9 a step
  ibvs_jacobian_gain: 0.8      # with the mouth placed (pixel + distance estimate): the image
                               # Jacobian's step removes this fraction of the error (the fixed
                               # gains above serve when it cannot be placed)
  ibvs_max_step_deg: 30.0      # an IBVS step moves J1 or J2 by at most this (a face far off
                               # centre, or a wrong detection, cannot swing the arm)
  ibvs_period_s: 0.2
  centred_px: 20.0             # the seed: error <= 20 px ...
  centred_hold_s: 3.0          # ... for 3 s
  sweep_deg: [5.0, -5.0, 15.0, -15.0, 25.0, -25.0, 35.0, -35.0]
  sweep_dwell_s: 0.6
  scoop_lift_mm: 45.0
  scoop_drag_mm: 10.0
  scoop_retries: 2
  person_back_s: 1.0
  picks: [pick_1, pick_2, pick_3]
  near_face_m: 0.10            # P12: within this distance of the mouth ...
  near_face_margin_m: 0.02     # (+ margin for the head's sway)
  near_face_speed_mps: 0.03    # ... every move is slowed so the spoon stays under this speed
                               # (in simulation and on the firmware alike)
  via_deg: [-30.0, 110.0, -110.0, 0.0]   # waypoint between the bowl and the face: spoon level,
                                         # clear of the face (the direct joint path passes 6 cm from it)
  approach_lost_checks: 3      # approach: this many checks (ibvs_period_s apart) without the face,
                               # where the camera should see it, stop the arm and pause (u10)
  placement_error_mm: 10.0     # the placed mouth's error bound along the approach, deep side (the
                               # mouth beyond the truth): the measured p99 of the fused placement
                               # (make bench, vision: placement_mm; 7.4 mm over 1200 frames with
                               # head turns and light) plus the calibration's residual (0 for the
                               # simulated camera); the pre-run check adds it to keep-out + bowl
                               # reach + head motion (docs/vision.md)
  placement:                   # the mouth placed from views along the arm's own motion
    parallax_deg: 15.0         # after centring, J1 turns + and - this and back: views 47-51 mm apart
    sigma_px: 2.5              # a view's mouth-pixel noise (px), the head's sway included (measured)
    eye_spacing_rel_sigma: 0.02  # the eyes' cue along its ray, of the range (measured on the
                               # simulated person; 0.06 for an adult whose own spacing is not set)
    min_views: 3               # fewer good views: the approach does not start (u10)
    min_baseline_m: 0.03       # refused below this baseline ...
    min_angle_deg: 8.0         # ... or this angle between the rays
    max_residual_px: 8.0       # a view this far from the triangulated mouth: refused
    gate_sigma: 3.0            # triangulated and eye-spacing mouths this many sigma apart: refused
    retries: 1                 # a refused set is viewed again this many times before the pause
    min_face_contrast: 12.0    # a view whose face's grey levels spread less (blurred, std) ...
    min_face_snr: 3.0          # ... or whose contrast / noise is under this: refused, too dark or
                               # backlit (robobk/vision/quality.py; even light reads 52 and 16)
    deep_cap_sigma: 0.0        # the fused mouth at most this many of the views' sigma beyond the
                               # triangulated mouth (the eyes' cue errs deep for a head turned
                               # away; 1.0 left p99 11.3 mm deep, 0: 7.4 mm; make bench)
  load:                        # the spoon's load cell decides (robobk.feeding.load)
    portion_min_g: 5.0         # u3: the scoop weighs at least this (a portion is ~10 g); less:
                               # scoop again (scoop_retries), then pause and ask (u10)
    bite_drop_g: 4.0           # u6: held at the mouth, the load falls this far below its peak
                               # (at most portion_min_g, so the smallest accepted portion counts)
    samples: 3                 # fresh 80 Hz samples averaged for each decision (37.5 ms)

# Runtime safety properties P10-P13 (shared/spec/feeding-net.md), checked by the plant at every
# simulation step (read by robobk.safety.load_safety_limits); a breach fails the run.
safety:
  estop_place: X8              # P10: in this place, from estop_bound_s after entering it,
  estop_bound_s: 0.05          #      the drives are off and no joint moves
  level_places: [X4, X5, X6]   # P11: from the end of X3 to the end of X6 ...
  pitch_tol_deg: 10.0          #      ... the spoon's pitch stays within this
  near_face_m: 0.10            # P12: within this distance of the mouth ...
  max_speed_near_face_mps: 0.05  #    ... the spoon moves no faster than this,
  keepout_m: 0.02              #      and never comes this close to the mouth point
  speed_tol_mps: 0.0001        #      (numerical tolerance of the speed check)
  # the spoon geometry all of this was verified with (robobk.urdf's tool link: its collision
  # boxes and the joint carrying it; robobk.config.urdf.spoon_geometry): a run with another
  # bowl is refused until it is re-verified and these are re-made
  spoon_geometry_sha256: df9347898f8442d7488a3b813b3b1b711bc61188647ab154663fe8eb6a602790
  spoon_bowl_reach_mm: 23.8
  contact_limit_n: 4.0         # the spoon's load cell: |force| beyond this is a contact: the
                               # firmware halts (alarm CONTACT, its CONTACT_LIMIT), the Drake plant
                               # too, and the meal stops (u8); 0.5..4 N (docs/safety-case.md)
