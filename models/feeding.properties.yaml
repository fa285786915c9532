# Net-level properties of the feeding net (P1-P7 of docs/feeding-net.md), checked by
# `robobk verify models/feeding.net.yaml`. Schema: docs/properties-format.md.
# Formulas name places (X0-X10) and signals (u1-u11, food_located), never transition
# names, so the same file checks the YAML net and its PNML export.
format: robobk-properties/1
net: feeding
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
  # Timed properties (docs/verification.md, "Timed verification"): the net as a time Petri
  # net, each transition's interval from the place timeouts and the control period of the
  # configuration named under `timing`; bounds in seconds.
  - id: T1
    text: 'A pressed stop is obeyed within 0.1 s: from the instant a stop (u8) occurs, the
      robot is in X8 within 0.1 s.'
    formula: AG (u8 -> AF[0,0.1] X8)
  - id: T2
    text: 'The approach ends within its bound: from entering X5, the spoon reaches the
      feeding position (X6), moves away (X7), pauses (X9) or stops (X8) within 30.1 s.'
    formula: AG (X5 -> AF[0,30.1] (X6 | X7 | X8 | X9))
  - id: T3
    text: 'The spoon never waits at the face longer than 30.1 s: X6 is left within 30.1 s.'
    formula: AG (X6 -> AF[0,30.1] !X6)
  - id: T4
    text: 'Each bite ends, or the arm rests, within 160 s: from the food found (X2) through
      the scoop, the face search, the approach, the feeding and the retract, the robot is
      searching for the next bite (X1) or resting (X0, X8, X9, X10).'
    formula: AG (X2 -> AF[0,160] (X1 | X0 | X8 | X9 | X10))
  - id: T5
    text: 'The retract ends within 20.1 s: X7 is left within 20.1 s (next bite, meal over,
      or the stop its timeout gives).'
    formula: AG (X7 -> AF[0,20.1] !X7)
  - id: T6
    text: 'The search for food ends within 10.1 s: X1 is left within 10.1 s (food found,
      none found, or a pause or stop).'
    formula: AG (X1 -> AF[0,10.1] !X1)
timing:
  config: supervisor.yaml
