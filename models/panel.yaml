# The web panel (robobk serve; read by robobk.panel.config.load_panel_config).
# Every control posts one signal of the net with source "user:web"; the net decides.
# `offers` maps a place to the signal the control posts there: the button is enabled when
# the current place is one of them and the net enables that signal.  Names are the buttons'
# accessible names.
controls:
  - {id: start, name: Start meal, offers: {X0: u1}}
  - {id: pause, name: Pause, offers: {X1: u10, X2: u10, X3: u10, X4: u10, X5: u10, X6: u10}}
  # in X9 after a pause: the interrupted step goes on from where the arm stands (no re-homing);
  # after a released stop: the confirmation, which sends the arm home
  - {id: resume, name: Resume, offers: {X9: u1}}
  # where the net waits for the person: the bite is taken (X6), the person is back (X10)
  - {id: next, name: Next bite, offers: {X6: u6, X10: u7}}
  # leave the latched stop for the confirmation place (X9): the caregiver's alone, confirmed
  # (the person's switch never offers it; the API needs "confirm": true)
  - {id: release, name: Release stop, offers: {X8: u9}, caregiver: true}
  - {id: stop, name: Stop, offers: {"*": u8}}     # "*": wherever the net enables it
  # the spoon backs off to the approach's start (X7, the retract; no bite counted), no stop
  - {id: move_away, name: Move away, offers: {X5: move_away, X6: move_away}}
# "Done eating": the meal ends and the arm moves away and parks, by these signals in turn
# (each an event through the net, source user:web).  Mid-meal: pause (u10 -> X9), then the
# end while paused (u10 -> X0: park).  At the mouth (X6): u6 (not counted as a bite) -> X7
# retract, which ends the meal (u10 -> X0).  In a pause: u10 (after a released stop the net
# refuses it: Resume sends the arm home there).  Never in the latched stop (X8).
done_eating: {X1: [u10, u10], X2: [u10, u10], X3: [u10, u10], X4: [u10, u10], X5: [u10, u10],
              X6: [u6], X7: [], X9: [u10], X10: [u10]}
stop_control: stop             # any authenticated client may use it (the others need control)
heartbeat:
  timeout_s: 1.0               # the controlling client silent this long ...
  places: [X4, X5, X6]         # ... while the spoon is near the face: pause
  signal: u10
single_switch:
  scan_s: 1.2                  # the highlight moves to the next enabled control this often
  long_press_s: 1.0            # holding the switch this long presses Stop
  select_key: Enter            # two-switch mode: Space steps, this key selects (Enter, Shift, Control, Alt)
mouth_open:                    # "open your mouth for the next bite" (simulate/serve --mouth-open)
  # open: vision's face.mouth_open_ratio (models/vision.yaml: inner-lip gap / mouth width)
  closed_ratio: 0.08           # at or below this: closed (on the spoon)
  hold_s: 1.0                  # held open this long starts the approach (X4 -> X5)
  closed_hold_s: 0.5           # closed this long at the stand-off counts the bite (X6 -> X7)
  wait_s: 60.0                 # the face search's timeout (the net's X4 20 s) while waiting for it
settings:
  max_bites: 10                # the bowl's portions (a meal never asks for more)
  eye_distance_mm: [45.0, 80.0]  # the person's eye spacing the page accepts (adults: ~50-75)
connections:                   # so that a Stop always gets through (robobk/panel/gate.py)
  max_open: 256                # open connections at most (and below the file limit less reserve_fds)
  reserve_fds: 64              # file descriptors kept for the server's own files
  slow_client_s: 10.0          # an HTTP connection must complete a request this soon
# What the page says in each place, in the words of a meal (the place code is shown small).
# say: what is happening; next: what to do; mouth_open / finished / moving: instead of say
# in a mouth-open meal, once the meal is over, while the arm still moves.
screens:
  X0: {say: "Ready for the meal", next: "Press Start meal to begin.",
       finished: "The meal is over", moving: "Moving the arm home"}
  X1: {say: "Looking at the bowl for food", next: "Press Pause to hold the arm, Stop to stop it."}
  X2: {say: "Moving to the bowl", next: "Press Pause to hold the arm, Stop to stop it."}
  X3: {say: "Scooping food", next: "Press Pause to hold the arm, Stop to stop it."}
  X4: {say: "Looking for your face", next: "Look towards the camera.",
       mouth_open: "Waiting for you to open your mouth"}
  X5: {say: "Bringing the spoon to your mouth",
       next: "Keep still; press Move away to back the spoon off, Stop at any time."}
  X6: {say: "Take the bite",
       next: "Press Next bite when you have it, Move away, or Done eating."}
  X7: {say: "Moving away from your mouth", next: "The next bite follows by itself."}
  X8: {say: "Stopped — a caregiver must release the stop",
       next: "Caregiver: check the person and the arm, then press Release stop."}
  X9: {say: "Paused: the arm holds still",
       next: "Press Resume to go on from here (after a stop: to send the arm home), or Stop."}
  X10: {say: "Nothing to do: no food in the bowl, or nobody in view",
        next: "Refill the bowl or come back into view, then press Next bite."}
