# The simulated person (read by robobk.sim.person.load_person).  Where the person sits is the
# scene's (models/scene.dmd.yaml); this file says how the person behaves.
# Triggers: place (the robot's state, shown on its status display) and visit (the k-th
# time), at_s (simulated time), spoon_within_m (spoon to mouth); then after_s delay.
person:
  name: cooperative
  description: takes every bite after a short delay, head swaying a little
  bite_delay_s: 1.5            # the spoon must be still and within bite_reach_m this long
  bite_reach_m: 0.08           # the person leans in to take a bite this far (spoon to mouth)
  # "open your mouth for the next bite": ready for it once the display has shown X4 (the
  # loaded spoon held in front of the face) for after_s, the person opens the mouth and
  # keeps it open (at most hold_open_s) until the bite; null: never (only for a spoon
  # within mouth_open_within_m)
  open_mouth_for_bite: {place: X4, after_s: 1.0, hold_open_s: 30.0}
  head_motion:
    amplitude_m: [0.002, 0.002, 0.002]
    period_s: [6.0, 8.0, 7.0]
  behaviours: []
