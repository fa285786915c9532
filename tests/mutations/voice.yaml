# Mutations of the voice commands' safety checks (robobk/voice): each must fail the named,
# fast test.
mutations:
  - id: voice-presses-a-caregivers-control
    mechanism: a voice phrase never presses a caregiver's control (Release stop), even one a file past its check names
    file: robobk/voice/commands.py
    find: |
      if control.caregiver:
    replace: |
      if False:
    kills:
      - tests/robobk/voice/test_voice_commands.py::test_a_caregiver_control_is_never_pressed_by_voice_even_if_a_file_asked
  - id: voice-file-names-a-caregivers-control
    mechanism: a voice file giving a caregiver's control a phrase is refused when loaded
    file: robobk/voice/config.py
    find: |
      if panel.control(c.control).caregiver:
    replace: |
      if False:
    kills:
      - "tests/robobk/voice/test_voice_commands.py::test_a_voice_file_that_breaks_a_rule_is_refused_naming_expected_and_found[a caregiver's control]"
