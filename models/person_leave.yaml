# Leaves the camera's view during the first face search and does not come back: X4 times
# out (u11) into X10, where the robot waits and finally stops the meal (u10, X0).
person:
  name: leave_view
  description: gets up and leaves during the first face search
  behaviours:
    - do: leave_view
      when: {place: X3, visit: 1, after_s: 0.5}
      duration_s: null
      away_m: 0.8
