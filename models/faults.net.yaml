# Faults composed with the feeding net and the plant (docs/verification.md).
# A fault (camera lost, serial link lost, motor stall) may occur whenever the plant allows it;
# while it is pending the supervisor's only possible reaction is u8 (the watchdog / fault
# handler), after which only u9, u8 and the confirming u1 are possible until the fault is cleared.
format: robobk-net/1
name: faults
description: 'Fault injection: every fault must drive the supervisor to X8 or X9 (P9).'
places:
- {name: fault_free, description: 'no fault pending'}
- {name: camera_lost, description: 'camera frames stopped'}
- {name: link_lost, description: 'serial link to the controller lost'}
- {name: motor_stalled, description: 'a motor stalled during a move'}
- {name: fault_handled, description: 'fault reacted to; cleared by a confirmed re-home (u1 from X9)'}
transitions:
- {name: camera_fails, label: camera_fault, inputs: [fault_free], outputs: [camera_lost]}
- {name: link_fails, label: link_fault, inputs: [fault_free], outputs: [link_lost]}
- {name: motor_stalls, label: stall_fault, inputs: [fault_free], outputs: [motor_stalled]}
- {name: react_camera, label: u8, description: 'fault handler: e-stop', inputs: [camera_lost], outputs: [fault_handled]}
- {name: react_link, label: u8, description: 'host watchdog: e-stop', inputs: [link_lost], outputs: [fault_handled]}
- {name: react_stall, label: u8, description: 'stall detected: e-stop', inputs: [motor_stalled], outputs: [fault_handled]}
- {name: handled_u8, label: u8, inputs: [fault_handled], outputs: [fault_handled]}
- {name: handled_u9, label: u9, inputs: [fault_handled], outputs: [fault_handled]}
- {name: handled_u1, label: u1, description: 'a person confirmed: fault cleared', inputs: [fault_handled], outputs: [fault_free]}
- {name: ok_u8, label: u8, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u1, label: u1, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u2, label: u2, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u3, label: u3, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u4, label: u4, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u5, label: u5, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u6, label: u6, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u7, label: u7, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u9, label: u9, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u10, label: u10, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_u11, label: u11, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_food_located, label: food_located, inputs: [fault_free], outputs: [fault_free]}
- {name: ok_move_away, label: move_away, inputs: [fault_free], outputs: [fault_free]}
initial: {fault_free: 1}
