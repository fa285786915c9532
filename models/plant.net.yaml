# Plant abstraction composed with the feeding net (docs/verification.md, "Composition").
# Transitions synchronise with the feeding net on their labels: each signal of the
# supervisor fires one feeding transition together with one plant transition below.
# The bowl starts with `bowl` portions; `robobk verify ... --portions K` sets it.
format: robobk-net/1
name: plant
description: 'Drives, arm motion, spoon and bowl, as far as the supervisor''s signals change them.'
places:
- {name: drives_disabled, description: 'motor drivers off (EN high)'}
- {name: drives_enabled, description: 'motor drivers on'}
- {name: arm_idle, description: 'no motion in progress'}
- {name: arm_moving, description: 'a trajectory is executing'}
- {name: spoon_empty, description: 'nothing on the spoon'}
- {name: spoon_loaded, description: 'food on the spoon'}
- {name: bowl, description: 'portions left in the bowl'}
transitions:
- {name: u1_enable, label: u1, description: 'start or confirm: drives on', inputs: [drives_disabled], outputs: [drives_enabled]}
- {name: u1_keep, label: u1, description: 'start with drives already on', inputs: [drives_enabled], outputs: [drives_enabled]}
- {name: u1_resume_move, label: u1, description: 'resume: a confirmation restarts the interrupted move (drives on)', inputs: [drives_enabled, arm_idle], outputs: [drives_enabled, arm_moving]}
- {name: fl_move, label: food_located, description: 'food seen (needs a portion): move to the bowl', inputs: [arm_idle, bowl], outputs: [arm_moving, bowl]}
- {name: u2_arrive, label: u2, description: 'at the scoop approach pose', inputs: [arm_moving], outputs: [arm_idle]}
- {name: u3_scoop, label: u3, description: 'scoop one portion', inputs: [spoon_empty, bowl], outputs: [spoon_loaded]}
- {name: u3_loaded, label: u3, description: 'spoon still loaded from an interrupted cycle', inputs: [spoon_loaded], outputs: [spoon_loaded]}
- {name: u4_move, label: u4, description: 'face found: approach the mouth', inputs: [arm_idle], outputs: [arm_moving]}
- {name: u5_arrive, label: u5, description: 'at the stand-off', inputs: [arm_moving], outputs: [arm_idle]}
- {name: u6_bite, label: u6, description: 'bite taken: spoon empty, retract begins', inputs: [spoon_loaded, arm_idle], outputs: [spoon_empty, arm_moving]}
- {name: u7_settle, label: u7, description: 'next bite: retract finished', inputs: [arm_moving], outputs: [arm_idle]}
- {name: u7_idle, label: u7, description: 'next bite from rest', inputs: [arm_idle], outputs: [arm_idle]}
- {name: u10_halt, label: u10, description: 'pause or stop: motion halts', inputs: [arm_moving], outputs: [arm_idle]}
- {name: u10_idle, label: u10, description: 'pause or stop at rest', inputs: [arm_idle], outputs: [arm_idle]}
- {name: move_away_moving, label: move_away, description: 'move away from the mouth during the approach: the retract follows', inputs: [arm_moving], outputs: [arm_moving]}
- {name: move_away_idle, label: move_away, description: 'move away from the mouth at the stand-off: the retract starts', inputs: [arm_idle], outputs: [arm_moving]}
- {name: u8_stop_moving_on, label: u8, description: 'e-stop: halt, drives off', inputs: [arm_moving, drives_enabled], outputs: [arm_idle, drives_disabled]}
- {name: u8_stop_idle_on, label: u8, description: 'e-stop at rest: drives off', inputs: [arm_idle, drives_enabled], outputs: [arm_idle, drives_disabled]}
- {name: u8_stop_moving_off, label: u8, description: 'e-stop while moving with drives off', inputs: [arm_moving, drives_disabled], outputs: [arm_idle, drives_disabled]}
- {name: u8_stop_idle_off, label: u8, description: 'e-stop at rest, drives already off', inputs: [arm_idle, drives_disabled], outputs: [arm_idle, drives_disabled]}
- {name: camera_guard, label: camera_fault, description: 'the camera can fail while powered', inputs: [drives_enabled], outputs: [drives_enabled]}
- {name: link_guard, label: link_fault, description: 'the serial link can fail while the drives are on', inputs: [drives_enabled], outputs: [drives_enabled]}
- {name: stall_guard, label: stall_fault, description: 'a motor can stall only while moving', inputs: [arm_moving], outputs: [arm_moving]}
initial: {drives_disabled: 1, arm_idle: 1, spoon_empty: 1, bowl: 3}
