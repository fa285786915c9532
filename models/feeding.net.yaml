# The feeding robot's behaviour, declared as data (schema: docs/net-format.md).
# Reconstruction of section 4.3 of the source thesis (see docs/feeding-net.md).
# This file is the single source of truth: `robobk check` and `robobk verify`
# model-check it, the supervisor executes it. models/feeding.pnml is generated
# from it with `robobk export models/feeding.net.yaml models/feeding.pnml`.
format: robobk-net/1
name: feeding
description: 'The feeding robot''s supervisor: one token marks the current state (X0-X10); transitions
  are labelled with the input signals u1-u11, food_located and move_away; the places from_X*
  remember where the hold place X9 was entered from.'
places:
- name: X0
  description: 'waiting: arm parked at the home pose, drives may idle'
  action: park
- name: X1
  description: 'visual search for food: look at the bowl, decide whether food is there'
  action: search_food
  timeout:
    seconds: 10.0
    signal: u11
- name: X2
  description: 'positioning to food: move to the scoop approach pose'
  action: move_to_bowl
- name: X3
  description: 'grasping food: scoop (pick_1 -> pick_2 -> pick_3), spoon kept level after'
  action: scoop
- name: X4
  description: 'visual search for the face: camera sweep on joint 1 and centring'
  action: search_face
  timeout:
    seconds: 20.0
    signal: u11
- name: X5
  description: 'moving to the face: approach the mouth at reduced speed, stop at a stand-off'
  action: approach_mouth
- name: X6
  description: 'feeding: hold still at the stand-off while the user takes the bite'
  action: hold_for_bite
- name: X7
  description: 'repeat: retract to a safe pose; next bite or finish'
  action: retract
- name: X8
  description: 'EMERGENCY STOP: all motion stops, drives disabled; latched'
  action: emergency_stop
- name: X9
  description: 'waiting for confirmation: motion held; nothing moves until a person confirms'
  action: hold_for_confirmation
- name: X10
  description: 'no objects: nothing to pick or nobody to feed; wait for a person'
  action: wait_for_person
- name: from_X1
  description: 'X9 came from a pause in X1: Resume continues X1''s step from where the arm stands'
- name: from_X2
  description: 'X9 came from a pause in X2: Resume continues X2''s step from where the arm stands'
- name: from_X3
  description: 'X9 came from a pause in X3: Resume continues X3''s step from where the arm stands'
- name: from_X4
  description: 'X9 came from a pause in X4: Resume continues X4''s step from where the arm stands'
- name: from_X5
  description: 'X9 came from a pause in X5: Resume continues X5''s step from where the arm stands'
- name: from_X6
  description: 'X9 came from a pause in X6: Resume continues X6''s step from where the arm stands'
- name: from_X8
  description: 'a stop (X8), and X9 after its release: only the confirmation, which re-homes'
transitions:
- name: u1_X0_X1
  label: u1
  description: start command
  inputs: [X0]
  outputs: [X1]
- name: food_located_X1_X2
  label: food_located
  description: food found in the bowl
  inputs: [X1]
  outputs: [X2]
- name: u2_X2_X3
  label: u2
  description: positioning complete
  inputs: [X2]
  outputs: [X3]
- name: u3_X3_X4
  label: u3
  description: grasp confirmed
  inputs: [X3]
  outputs: [X4]
- name: u4_X4_X5
  label: u4
  description: face visually located (error <= 20 px for 3 s)
  inputs: [X4]
  outputs: [X5]
- name: u5_X5_X6
  label: u5
  description: feeding position reached
  inputs: [X5]
  outputs: [X6]
- name: u6_X6_X7
  label: u6
  description: feeding complete
  inputs: [X6]
  outputs: [X7]
- name: u7_X7_X1
  label: u7
  description: 'repeat feeding: next bite'
  inputs: [X7]
  outputs: [X1]
- name: u10_X7_X0
  label: u10
  description: 'stop: meal finished'
  inputs: [X7]
  outputs: [X0]
- name: u11_X1_X10
  label: u11
  description: 'target search failed: no food'
  inputs: [X1]
  outputs: [X10]
- name: u11_X4_X10
  label: u11
  description: 'target search failed: no face'
  inputs: [X4]
  outputs: [X10]
- name: u7_X10_X1
  label: u7
  description: 'repeat: bowl refilled or person back in view'
  inputs: [X10]
  outputs: [X1]
- name: u10_X10_X0
  label: u10
  description: stop
  inputs: [X10]
  outputs: [X0]
- name: u10_X1_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X1]
  outputs: [X9, from_X1]
- name: u10_X2_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X2]
  outputs: [X9, from_X2]
- name: u10_X3_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X3]
  outputs: [X9, from_X3]
- name: u10_X4_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X4]
  outputs: [X9, from_X4]
- name: u10_X5_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X5]
  outputs: [X9, from_X5]
- name: u10_X6_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X6]
  outputs: [X9, from_X6]
- name: u8_X0_X8
  label: u8
  description: emergency stop
  inputs: [X0]
  outputs: [X8, from_X8]
- name: u8_X1_X8
  label: u8
  description: emergency stop
  inputs: [X1]
  outputs: [X8, from_X8]
- name: u8_X2_X8
  label: u8
  description: emergency stop
  inputs: [X2]
  outputs: [X8, from_X8]
- name: u8_X3_X8
  label: u8
  description: emergency stop
  inputs: [X3]
  outputs: [X8, from_X8]
- name: u8_X4_X8
  label: u8
  description: emergency stop
  inputs: [X4]
  outputs: [X8, from_X8]
- name: u8_X5_X8
  label: u8
  description: emergency stop
  inputs: [X5]
  outputs: [X8, from_X8]
- name: u8_X6_X8
  label: u8
  description: emergency stop
  inputs: [X6]
  outputs: [X8, from_X8]
- name: u8_X7_X8
  label: u8
  description: emergency stop
  inputs: [X7]
  outputs: [X8, from_X8]
- name: u8_X9_X8
  label: u8
  description: 'emergency stop (X9''s memory stays with X8 until the release)'
  inputs: [X9]
  outputs: [X8]
- name: u8_X10_X8
  label: u8
  description: emergency stop
  inputs: [X10]
  outputs: [X8, from_X8]
- name: u9_X8_X9
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves'
  inputs: [X8, from_X8]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X1
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X1 is forgotten)'
  inputs: [X8, from_X1]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X2
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X2 is forgotten)'
  inputs: [X8, from_X2]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X3
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X3 is forgotten)'
  inputs: [X8, from_X3]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X4
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X4 is forgotten)'
  inputs: [X8, from_X4]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X5
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X5 is forgotten)'
  inputs: [X8, from_X5]
  outputs: [X9, from_X8]
- name: u9_X8_X9_from_X6
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves (the pause in X6 is forgotten)'
  inputs: [X8, from_X6]
  outputs: [X9, from_X8]
- name: u1_X9_X0
  label: u1
  description: 'a person confirmed the released stop: re-home, then wait'
  inputs: [X9, from_X8]
  outputs: [X0]
- name: u1_X9_X1
  label: u1
  description: 'resume: a person confirmed; X1''s step continues from where the arm stands'
  inputs: [X9, from_X1]
  outputs: [X1]
- name: u1_X9_X2
  label: u1
  description: 'resume: a person confirmed; X2''s step continues from where the arm stands'
  inputs: [X9, from_X2]
  outputs: [X2]
- name: u1_X9_X3
  label: u1
  description: 'resume: a person confirmed; X3''s step continues from where the arm stands'
  inputs: [X9, from_X3]
  outputs: [X3]
- name: u1_X9_X4
  label: u1
  description: 'resume: a person confirmed; X4''s step continues from where the arm stands'
  inputs: [X9, from_X4]
  outputs: [X4]
- name: u1_X9_X5
  label: u1
  description: 'resume: a person confirmed; X5''s step continues from where the arm stands'
  inputs: [X9, from_X5]
  outputs: [X5]
- name: u1_X9_X6
  label: u1
  description: 'resume: a person confirmed; X6''s step continues from where the arm stands'
  inputs: [X9, from_X6]
  outputs: [X6]
- name: u10_X9_X0_from_X1
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X1]
  outputs: [X0]
- name: u10_X9_X0_from_X2
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X2]
  outputs: [X0]
- name: u10_X9_X0_from_X3
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X3]
  outputs: [X0]
- name: u10_X9_X0_from_X4
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X4]
  outputs: [X0]
- name: u10_X9_X0_from_X5
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X5]
  outputs: [X0]
- name: u10_X9_X0_from_X6
  label: u10
  description: 'stop while paused: the meal ends, re-home'
  inputs: [X9, from_X6]
  outputs: [X0]
- name: move_away_X5_X7
  label: move_away
  description: 'move away from the mouth: retract to the approach''s start (no bite counted)'
  inputs: [X5]
  outputs: [X7]
- name: move_away_X6_X7
  label: move_away
  description: 'move away from the mouth: retract to the approach''s start (no bite counted)'
  inputs: [X6]
  outputs: [X7]
initial: {X0: 1}
