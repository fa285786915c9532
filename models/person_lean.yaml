# Leans into the spoon held in front of the face (5 cm/s, before the bite) and keeps pressing it with
# 8 N, beyond the load cell's contact limit (4 N): the cell halts the arm, u8, X8.
person:
  name: lean
  description: leans into the waiting spoon during the first hold and presses it
  behaviours:
    - do: lunge
      when: {place: X6, visit: 1, after_s: 0.1}
      speed_mps: 0.05
      push_n: 8.0
      duration_s: 4.0
