# SerialPlant options for the real arm: `robobk run --port /dev/ttyACM0 --hardware FILE`.
# Steps are motor steps, J1..J4.  On a real port `home_steps` and `park_steps` are required
# (what `robobk doctor` measured on this arm: never the defaults below), and the run refuses
# (exit 2, nothing moved) unless `home_steps` is what the board's EEPROM holds.  The other
# keys are optional (the defaults are shown).
home_on_start: true          # home every joint when the run starts
home_timeout_s: 30.0
home_steps: [0, 0, 0, 0]     # motor position where each switch opens (firmware HOME_POSITION)
homing_speed: [400, 400, 400, 0]
homing_pulloff: [40, 40, 40, 0]
park_steps: null             # motor steps to move to after homing, e.g. the home pose
max_segments: 8              # firmware MOVEs per non-trapezoidal trajectory (at most 8)
junction_dv: [40, 40, 40, 20] # steps/s an axis' speed may jump where two MOVEs meet
# `robobk doctor --port PORT` measures home_steps on the arm, stores them in the EEPROM and
# writes this file (hardware.yaml) with home_steps and park_steps filled in.
