# Lunges at the spoon held in front of the face: the head moves towards it at 0.3 m/s and
# presses it with 20 N, beyond the load cell's contact limit (safety.contact_limit_n, 4 N):
# the cell halts the arm (alarm CONTACT on the firmware), u8, X8, drives off.
person:
  name: lunge
  description: lunges at the waiting spoon during the first hold
  behaviours:
    - do: lunge
      when: {place: X6, visit: 1, after_s: 0.3}
      speed_mps: 0.3
      push_n: 20.0
      duration_s: 1.0
