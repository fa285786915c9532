# Turns away while the robot looks for the face on the first bite, for 25 s: the face
# search (X4) times out (u11, X10); when the face is back the robot goes on (u7).
person:
  name: turn_away
  description: turns away during the first face search, back after 35 s (X4 gives up at 30 s)
  behaviours:
    - do: turn_away
      when: {place: X3, visit: 1, after_s: 0.5}
      duration_s: 35.0
