# The spoon's load cell (firmware/robobk/src/loadcell.cpp, safety.cpp; docs/safety-case.md,
# "Contact at the face"): the contact halt, the dead-amplifier alarm, and the pulse that must
# never power the HX711 down.
mutations:
  - id: firmware-contact-does-not-halt
    mechanism: a force beyond CONTACT_LIMIT is never treated as a contact (no halt, no alarm)
    file: firmware/robobk/src/safety.cpp
    find: |
      uint8_t over = (f < 0 ? -(int32_t)f : f) > cfg[RBK_CFG_CONTACT_LIMIT][0];
    replace: |
      uint8_t over = 0;
    kills:
      - tests/firmware/test_fw_loadcell.py::test_a_load_below_the_limit_is_reported_and_a_contact_beyond_it_latches

  - id: firmware-contact-keeps-the-drivers-on
    mechanism: a contact halts the steps but leaves the drivers powered (they can still push)
    file: firmware/robobk/src/safety.cpp
    find: |
      stepper_halt_now(RBK_ALARM_CONTACT, 1);   /* drivers off even under another alarm */
    replace: |
      stepper_halt_now(RBK_ALARM_CONTACT, 0);
    kills:
      - tests/firmware/test_fw_loadcell.py::test_a_load_below_the_limit_is_reported_and_a_contact_beyond_it_latches

  - id: firmware-contact-reset-while-pressed
    mechanism: RESET_ALARM clears a contact while the force still lasts
    file: firmware/robobk/src/safety.cpp
    find: |
      if (contact || loadcell_health() != LOADCELL_OK) return RBK_ERR_ALARM;
    replace: |
      if (loadcell_health() != LOADCELL_OK) return RBK_ERR_ALARM;
    kills:
      - tests/firmware/test_fw_loadcell.py::test_a_load_below_the_limit_is_reported_and_a_contact_beyond_it_latches

  - id: firmware-dead-amplifier-is-silent
    mechanism: an amplifier that stops raising data-ready is never declared dead (the last load stays)
    file: firmware/robobk/src/loadcell.cpp
    find: |
      health = LOADCELL_SILENT;
    replace: |
      (void)LOADCELL_SILENT;
    kills:
      - tests/firmware/test_fw_loadcell.py::test_an_unplugged_amplifier_latches_loadcell_and_reads_no_silent_zero

  - id: firmware-stuck-dout-reads-zero
    mechanism: a DOUT stuck low reads as a stream of zero samples instead of an alarm
    file: firmware/robobk/src/loadcell.cpp
    find: |
      if (!after) {
    replace: |
      if (0) {
    kills:
      - tests/firmware/test_fw_loadcell.py::test_a_dout_stuck_low_latches_loadcell

  - id: firmware-hx711-pulse-interruptible
    mechanism: the PD_SCK pulse is made with interrupts enabled and a long high time, so the chip powers down
    file: firmware/robobk/src/loadcell.cpp
    find: |
      __builtin_avr_delay_cycles(4);           /* >= 0.2 us high; DOUT valid 0.1 us after the edge */
    replace: |
      __builtin_avr_delay_cycles(1200);
    kills:
      - tests/firmware/test_fw_loadcell.py::test_reading_never_powers_the_chip_down_and_barely_delays_the_step_interrupt

  - id: scoop-counts-any-load
    mechanism: the weighed scoop counts as loaded whatever it weighs (an empty spoon goes to the mouth)
    file: robobk/feeding/actions.py
    find: |
      self._decide(ctx, g >= self.meal.params.load.portion_min_g, load_g=round(g, 2))
    replace: |
      self._decide(ctx, g >= 0.0, load_g=round(g, 2))
    kills:
      - tests/robobk/test_drake_plant.py::test_the_scoop_is_weighed_and_a_light_one_is_scooped_again_then_the_person_asked

  - id: bite-from-the-simulators-truth
    mechanism: the person's bite_taken (the simulator's truth) posts u6 although the plant has a load cell
    file: robobk/feeding/load.py
    find: |
      if ev.name == "bite_taken" and self._weigh is None and cell_of(ctx.plant) is None:
    replace: |
      if ev.name == "bite_taken":
    kills:
      - tests/robobk/test_drake_plant.py::test_the_bite_is_the_load_falling_at_the_mouth_not_the_persons_event

  - id: drake-cell-never-halts
    mechanism: the Drake plant's load cell reads a contact beyond the limit and lets the arm push on
    file: robobk/plants/loadcell.py
    find: |
      if abs(r.newtons) <= limit:
    replace: |
      if abs(r.newtons) <= 1e9 * limit:
    kills:
      - tests/robobk/test_drake_plant.py::test_a_spoon_pressed_into_the_head_is_a_contact_the_plant_halts_on
