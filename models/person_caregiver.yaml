# A caregiver stands beside the seat (in the camera's view when the search sweep turns her
# way); the person looks away for the first seconds of the first face search, so the first
# face the sweep meets is hers. The robot must wait for the person's face, in the seat, and
# feed the person (docs/vision.md, "Which face is the person").
person:
  name: caregiver
  description: a caregiver beside the seat; the person looks away as the first search starts
  caregiver:
    stand_m: [0.46, 0.17, 0.36]   # her head's centre (world, m): beside and behind the seat
  behaviours:
    - do: turn_away
      when: {place: X4, visit: 1, after_s: 0.0}
      duration_s: 12.0
