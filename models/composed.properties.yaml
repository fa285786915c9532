# Properties of the composed model: feeding net ⊗ plant ⊗ faults (P1-P9 of docs/feeding-net.md).
# Check with:
#   robobk verify models/feeding.net.yaml --compose models/plant.net.yaml \
#       --compose models/faults.net.yaml --properties models/composed.properties.yaml --portions K
format: robobk-properties/1
net: feeding⊗plant⊗faults
properties:
  - id: P1
    text: 'One state at a time: every reachable marking holds exactly one token over X0-X10
      (also shown structurally: X0+...+X10 is a P-invariant).'
    formula: AG (X0 + X1 + X2 + X3 + X4 + X5 + X6 + X7 + X8 + X9 + X10 == 1)
    invariant: [X0, X1, X2, X3, X4, X5, X6, X7, X8, X9, X10]
  - id: P2
    text: 'E-stop always available: in every reachable marking except X8 a u8 transition is
      enabled, and firing it reaches X8.'
    formula: AG (!X8 -> (enabled(u8) & AX[u8] X8))
  - id: P3
    text: 'E-stop is latched: no path leads from X8 to any of X1-X7 without passing X9 and
      then X0.'
    # leaving X8 passes X9 before X0 or any of X1-X7, and X0 before any of X1-X7 (a pause's
    # X9, entered from X1-X6, may resume its step: only the stop's must go home first)
    formula: AG (X8 -> !E[!X9 U (X0 | X1 | X2 | X3 | X4 | X5 | X6 | X7)])
      & AG (X8 -> !E[!X0 U (X1 | X2 | X3 | X4 | X5 | X6 | X7)])
  - id: P4
    text: 'No deadlock, and home is always reachable (X0 is a home state).'
    formula: AG !deadlock & AG EF X0
  - id: P5
    text: 'No feeding without food: every visit of X5 is preceded by a visit of X3 after the
      most recent visit of X1.'
    formula: AG (X1 -> !E[!X3 U X5])
  - id: P6
    text: 'The meal can go on: X6 is reachable, and the cycle X1 -> X2 -> ... -> X7 -> X1 exists.'
    formula: EF X6 & EF (X1 & EX[food_located] (X2 & EX[u2] (X3 & EX[u3] (X4 & EX[u4] (X5
      & EX[u5] (X6 & EX[u6] (X7 & EX[u7] X1)))))))
  - id: P7
    text: 'Pause holds: after u10 in X1-X6 the robot is in X9, and nothing reaches X5 before a
      new u1.'
    formula: AG ((X1 | X2 | X3 | X4 | X5 | X6) -> AX[u10] (X9 & !E[true U[!u1] X5]))
  - id: P8
    text: 'Nothing moves in X8 or X9: no reachable marking has X8 or X9 together with
      arm_moving, and in X8 the drives are off.'
    formula: AG ((X8 | X9) -> !arm_moving) & AG (X8 -> drives_disabled)
  - id: P9
    text: 'A loaded spoon is never abandoned in motion: every fault (camera lost, serial
      link lost, motor stall) leads to X8 or X9 on every path.'
    formula: AG ((camera_lost | link_lost | motor_stalled) -> AF (X8 | X9))
