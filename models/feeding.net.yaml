# The feeding robot's behaviour, declared as data (schema: docs/net-format.md).
# Reconstruction of section 4.3 of the source thesis (see docs/feeding-net.md).
# This file is the single source of truth: `robobk check` and `robobk verify`
# model-check it, the supervisor executes it. models/feeding.pnml is generated
# from it with `robobk export models/feeding.net.yaml models/feeding.pnml`.
format: robobk-net/1
name: feeding
description: 'The feeding robot''s supervisor: one token marks the current state (X0-X10); transitions
  are labelled with the input signals u1-u11 and food_located.'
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
  outputs: [X9]
- name: u10_X2_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X2]
  outputs: [X9]
- name: u10_X3_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X3]
  outputs: [X9]
- name: u10_X4_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X4]
  outputs: [X9]
- name: u10_X5_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X5]
  outputs: [X9]
- name: u10_X6_X9
  label: u10
  description: 'pause: motion halts and holds'
  inputs: [X6]
  outputs: [X9]
- name: u8_X0_X8
  label: u8
  description: emergency stop
  inputs: [X0]
  outputs: [X8]
- name: u8_X1_X8
  label: u8
  description: emergency stop
  inputs: [X1]
  outputs: [X8]
- name: u8_X2_X8
  label: u8
  description: emergency stop
  inputs: [X2]
  outputs: [X8]
- name: u8_X3_X8
  label: u8
  description: emergency stop
  inputs: [X3]
  outputs: [X8]
- name: u8_X4_X8
  label: u8
  description: emergency stop
  inputs: [X4]
  outputs: [X8]
- name: u8_X5_X8
  label: u8
  description: emergency stop
  inputs: [X5]
  outputs: [X8]
- name: u8_X6_X8
  label: u8
  description: emergency stop
  inputs: [X6]
  outputs: [X8]
- name: u8_X7_X8
  label: u8
  description: emergency stop
  inputs: [X7]
  outputs: [X8]
- name: u8_X9_X8
  label: u8
  description: emergency stop
  inputs: [X9]
  outputs: [X8]
- name: u8_X10_X8
  label: u8
  description: emergency stop
  inputs: [X10]
  outputs: [X8]
- name: u9_X8_X9
  label: u9
  description: 'e-stop released: wait for confirmation, nothing moves'
  inputs: [X8]
  outputs: [X9]
- name: u1_X9_X0
  label: u1
  description: 'a person confirmed: re-home, then wait'
  inputs: [X9]
  outputs: [X0]
initial: {X0: 1}
