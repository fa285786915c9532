# Asks for a pause while the robot scoops: u10, X9, the arm decelerates and holds.
person:
  name: pause
  description: asks for a pause mid-scoop on the first bite
  behaviours:
    - do: ask_pause
      when: {place: X3, visit: 1, after_s: 0.3}
