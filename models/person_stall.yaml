# Holds the arm back while it moves towards the face: joint J2 would need more torque than
# its stepper gives, it stalls (missed steps), the plant reports it: u8, X8, drives off.
person:
  name: stall
  description: pushes against the upper arm during the first face search
  behaviours:
    - do: overload
      when: {place: X4, visit: 1, after_s: 0.2}
      joint: J2
      torque_Nm: 1.5
      duration_s: 5.0
