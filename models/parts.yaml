# RoboBK printed parts: what `robobk parts` needs beyond models/arm.yaml (read by
# robobk.parts.spec.load_parts; schema and ranges: robobk/parts/spec.py, docs/build.md
# "Printed parts").  Millimetres, grams, seconds.  The link lengths are NOT here: they come
# from the DH table of models/arm.yaml (d1 column height, a2 upper arm, a3 forearm, a4 spoon
# lever; d2, d3, d4 the lateral offsets), so a changed length there changes the parts, the
# generated URDF and its masses together.
print:
  bed_mm: [220.0, 220.0, 250.0]  # x, y, z of the printer's build volume
  tolerance_mm: 0.2              # clearance added to every hole and pocket (0.05..0.6)
  wall_mm: 3.0                   # structural wall thickness of the printed parts (1.2..10)
  perimeter_mm: 1.2              # solid shell the slicer lays (perimeters, top/bottom: 0.4..4)
  infill: 0.4                    # infill fraction inside the shell (0.05..1)
  density_g_cm3: 1.24            # PLA (1.0..1.6)
  flow_mm3_s: 6.0                # mean extruded volume per second, travel included (1..40)
  layer_mm: 0.2                  # layer height (0.05..0.4)
  layer_s: 3.0                   # time per layer change and travel (0..20)
fits:
  bearing_press_mm: -0.05        # bore of a pressed bearing seat minus the bearing's OD (-0.3..0.3)
  shaft_clearance_mm: 0.15       # bore minus shaft for a turning fit (0..0.6)
# the column split of the DH table: the base plate's height (Joint_1 above the underside),
# and how the shoulder's lateral offset d2 splits between the column and the upper arm
geometry:
  base_height_mm: 37.0           # Joint_1 above the base's underside; d1 - this = column
  base_size_mm: [160.0, 140.0]   # base plate footprint (URDF x across, y forward)
  column_diameter_mm: 80.0
  shoulder_lateral_mm: 34.0      # of d2: the shoulder joint off the column axis (URDF -x)
  link_section_mm: [25.0, 40.0]  # upper arm: thickness along the joint axis, width across it
  forearm_section_mm: [22.0, 30.0]
# HTD-3M belts: pulley teeth; pitch 3 mm; a printed hub's tooth grooves are modelled
belts:
  pitch_mm: 3.0
  width_mm: 9.0
  J1: {motor_teeth: 15, joint_teeth: 90, centre_mm: 82.0}
  J2: {motor_teeth: 15, joint_teeth: 75, centre_mm: 94.0}    # the lower motor
  J3: {motor_teeth: 15, joint_teeth: 75, centre_mm: 45.0}    # the upper one
# catalogue parts (masses from the sellers' datasheets; weigh yours and edit)
motors:
  J1: {model: 42BYGH40, frame_mm: 42.3, length_mm: 40.0, mass_g: 280.0}
  J2: {model: 42BYGH47, frame_mm: 42.3, length_mm: 48.0, mass_g: 350.0}
  J3: {model: 42BYGH47, frame_mm: 42.3, length_mm: 48.0, mass_g: 350.0}
  J4: {model: 28BYJ-48, frame_mm: 28.0, length_mm: 19.0, mass_g: 37.0}
nema17:
  hole_spacing_mm: 31.0          # M3 holes on a 31 mm square
  boss_diameter_mm: 22.0         # the motor's centring boss
  screw_mm: 3.0
  slot_mm: 4.0                   # J2/J3 mounts: holes slotted along the belt (its tensioner)
bearings:                        # bore x outer diameter x width, mass
  column: {model: 61808ZZ, bore_mm: 40.0, od_mm: 52.0, width_mm: 7.0, mass_g: 28.0}
  joint: {model: 61810ZZ, bore_mm: 50.0, od_mm: 65.0, width_mm: 7.0, mass_g: 52.0}
  idler: {model: 683ZZ, bore_mm: 3.0, od_mm: 7.0, width_mm: 3.0, mass_g: 0.5}
camera:                          # the OV5640 UVC board of models/camera.yaml (docs/vision.md)
  board_mm: [22.0, 32.0]         # across the joint axis, along the forearm: a module at most 22 mm
                                 # across (as the hand model's camera); a 32 mm one touches the
                                 # upper arm at home or the spoon at detect (the assembly check)
  hole_spacing_mm: 17.0          # its M2 holes, this far apart
  lens_holder_mm: 16.0           # the M12 holder's square footprint
  mass_g: 8.0
  offset_mm: 4.41                # the camera's axis this far back from the wrist along the forearm
  across_mm: 2.5                 # ... and this far off the forearm's mid-plane, along the joint axis
  forward_mm: 44.1               # the lens's optical centre ahead of the forearm's axis
  depth_mm: 12.0                 # lens holder and board: the board's back this far behind it
  tilt_deg: 88.8                 # the optical axis's roll about the joint axis (Joint_camera)
load_cell:                       # a bar cell under the spoon (TAL221-type, 100 g .. 1 kg)
  size_mm: [34.0, 6.35, 6.35]    # length, width, height
  hole_spacing_mm: 5.0           # two M3 (or M2.5) holes at each end, this far apart
  mass_g: 5.0
spoon:                           # the steel spoon (not printed): its handle into the holder
  handle_mm: [8.0, 2.0]          # width, thickness
  mass_g: 10.0                   # a light feeding spoon; weigh yours
