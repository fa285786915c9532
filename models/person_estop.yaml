# Presses the emergency stop while the spoon approaches the mouth: u8, X8, drives off.
person:
  name: estop
  description: presses the e-stop mid-approach on the first bite
  behaviours:
    - do: press_estop
      when: {place: X5, visit: 1, after_s: 0.5}
