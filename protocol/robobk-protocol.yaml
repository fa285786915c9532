# RoboBK wire protocol: the single source of every constant shared by the firmware and the host.
# scripts/gen_protocol.py turns this file into firmware/robobk/src/protocol_gen.h (constants,
# field structs, pack/unpack functions) and robobk/hardware/protocol_gen.py (enums, struct
# formats, limits); tests/firmware/test_fw_protocol_gen.py fails if they drift.
# Multi-byte fields are little-endian, except the CRC, which is sent high byte first.
version: 4
firmware_version: 0x0400     # PING reports it; the host's doctor compares it
f_cpu: 16000000              # the Uno's crystal: timers, baud divisor, the simulator's clock
baud: 115200
watchdog_ms: 250          # no valid frame for this long while drivers are enabled -> stop, drivers off
frame:
  # on the wire: <0x00> COBS(<len:u8><seq:u8><payload: type:u8 + fields><crc16:u16 big-endian>) <0x00>
  # len is the payload's length and the CRC covers it: a corruption that moves the frame's end
  # (a flipped bit that makes a delimiter, a lost tail, a lost delimiter) decodes to a length
  # that disagrees with len, and is refused whatever its CRC (protocol v2 lacked this: one
  # flipped bit could leave a shorter frame whose last two bytes were its CRC).
  layout: [len, seq, payload, crc]   # the decoded frame, in order; both codecs implement this one
  encoding: COBS          # Consistent Overhead Byte Stuffing: no 0x00 inside an encoded frame
  delimiter: 0x00         # before and after every frame; idle filler between frames
  max_payload: 58         # type byte + fields
  crc: CRC-16/CCITT-FALSE # poly 0x1021, init 0xFFFF, no reflection, no xor; over len, seq and payload
  crc_poly: 0x1021
  crc_init: 0xFFFF
  interbyte_timeout_ms: 20  # a frame whose bytes stop arriving for this long is dropped

limits:
  move_target_max: 0x3FFFFFFF   # |MOVE target| in steps: target - position stays an int32
  limit_debounce_ms: 4          # a limit input must read asserted this long to count
  contactor_settle_ms: 60       # the motor-power contactor must follow the e-stop circuit within this
  input_debounce_ms: 20         # hold (A1) / resume (A2) buttons
  loadcell_hz: 80               # the HX711's output data rate (RATE pin high): one sample per 12.5 ms
  loadcell_timeout_ms: 60       # no data-ready for this long (almost 5 periods) -> alarm LOADCELL
  loadcell_startup_ms: 400      # after reset: the HX711's power-up settling (4 periods) and margin

# Commands (host -> MCU).  args/reply are the fields after the type byte (reply after ACK + cmd).
# A field type "i32[4]" is four i32 named pos0..pos3 on the host and an array in C.
# idempotent commands are re-executed on a retransmission; the others are answered from the
# MCU's cache of its last reply, so a lost ACK never queues a move twice.
commands:
  PING:        {code: 0x01, idempotent: true,  args: [],
                reply: [[protocol, u8], [firmware, u16], [tick_hz, u16], [protocol_hash, u32]]}
  STATUS:      {code: 0x02, idempotent: true,  args: [],
                reply: [[state, u8], [alarm, u8], [homed, u8], [flags, u8], [queue, u8], [free, u8],
                        [pos, "i32[4]"], [load_mn, i16], [load_seq, u8]]}
  HOME:        {code: 0x03, idempotent: false, args: [[mask, u8]], reply: []}
  MOVE:        {code: 0x04, idempotent: false, args: [[pos, "i32[4]"], [duration_ms, u16]],
                reply: [[id, u8]]}
  STOP:        {code: 0x05, idempotent: false, args: [], reply: []}
  ESTOP:       {code: 0x06, idempotent: false, args: [], reply: []}
  ENABLE:      {code: 0x07, idempotent: false, args: [], reply: []}
  DISABLE:     {code: 0x08, idempotent: false, args: [], reply: []}
  RESET_ALARM: {code: 0x09, idempotent: false, args: [], reply: []}
  SET_CONFIG:  {code: 0x0A, idempotent: false, args: [[param, u8], [axis, u8], [value, i32]], reply: []}
  GET_CONFIG:  {code: 0x0B, idempotent: true,  args: [[param, u8], [axis, u8]], reply: [[value, i32]]}
  SAVE_CONFIG: {code: 0x0C, idempotent: false, args: [], reply: []}   # CONFIG_SAVED follows

# Replies (MCU -> host), same seq as the command they answer.
replies:
  ACK: {code: 0x40, fields: [[cmd, u8]]}          # followed by the command's reply fields
  NAK: {code: 0x41, fields: [[cmd, u8], [error, u8]]}

# Events (MCU -> host, unsolicited; seq is the MCU's event counter).
events:
  BOOT:      {code: 0x60, fields: [[cause, u8], [config, u8]]}  # cause: MCUSR bits (1 power-on, 2 external, 4 brown-out, 8 watchdog); config: a CONFIG_STATE
  MOVE_DONE: {code: 0x61, fields: [[id, u8], [pos, "i32[4]"]]}
  LIMIT_HIT: {code: 0x62, fields: [[mask, u8], [pos, "i32[4]"]]}
  ESTOP:     {code: 0x63, fields: [[source, u8]]}    # source: an ALARM code (ESTOP_PIN or ESTOP_CMD)
  WATCHDOG:  {code: 0x64, fields: []}
  FAULT:     {code: 0x65, fields: [[code, u8]]}      # code: an ALARM code
  HOMED:     {code: 0x66, fields: [[mask, u8], [pos, "i32[4]"]]}  # pos: the count where each switch opened, before HOME_POSITION replaced it
  HOLD:      {code: 0x67, fields: []}                # the hold button (A1) was pressed
  RESUME:    {code: 0x68, fields: []}                # the resume button (A2) was pressed
  CONFIG_SAVED: {code: 0x69, fields: [[ok, u8]]}     # SAVE_CONFIG finished (ok 1) or failed verification (0)

# NAK error codes.
errors:
  CRC: 1            # CRC mismatch (seq of the NAK is not trustworthy)
  FRAME: 2          # bad COBS encoding, payload too short or too long
  UNKNOWN: 3        # unknown command code
  ARGS: 4           # wrong argument length
  NOT_HOMED: 5      # MOVE before every joint is homed
  ALARM: 6          # an alarm is latched: RESET_ALARM, then HOME
  QUEUE_FULL: 7     # move queue full; retry after a MOVE_DONE
  DISABLED: 8       # drivers are disabled: ENABLE first
  BUSY: 9           # not allowed while moving, homing or saving the configuration
  RANGE: 10         # parameter, axis or value out of range

# STATUS.state
states:
  IDLE: 0
  MOVING: 1
  HOMING: 2
  ALARM: 3
  DISABLED: 4

# STATUS.alarm, ESTOP.source, FAULT.code
alarms:
  NONE: 0
  ESTOP_PIN: 1      # the e-stop circuit is open: button pressed or a wire cut
  ESTOP_CMD: 2
  WATCHDOG: 3
  LIMIT: 4          # a limit input asserted on a homed axis: switch hit or a wire cut
  HOMING_FAILED: 5
  CONTACTOR: 6      # the motor-power contactor's feedback disagrees with the e-stop circuit
  CONFIG: 7         # the EEPROM configuration is corrupt or foreign: refused, defaults in RAM
  CONTACT: 8        # the spoon's load cell read a force beyond CONTACT_LIMIT: steps halted, drivers off
  LOADCELL: 9       # the load cell's HX711 gave no sample for loadcell_timeout_ms, or its DOUT is stuck low

# BOOT.config
config_states:
  VALID: 0          # the EEPROM configuration was loaded
  BLANK: 1          # erased EEPROM: the defaults below are used
  CORRUPT: 2        # our magic, bad CRC or length: refused (alarm CONFIG)
  FOREIGN: 3        # another firmware's data or another layout version: refused (alarm CONFIG)

# STATUS.flags bits
flags:
  ENABLED: 0x01
  ESTOP_PIN: 0x02   # e-stop circuit open
  LIMIT_X: 0x04
  LIMIT_Y: 0x08
  LIMIT_Z: 0x10
  POWER: 0x20       # the contactor's feedback says motor power is on
  HOLD: 0x40        # hold button held
  RESUME: 0x80      # resume button held

# SET_CONFIG / GET_CONFIG parameters: per axis (0..3) unless noted; [min, max, default J1..J4]
config:
  MAX_SPEED:      {code: 1, min: 1, max: 20000, default: [800, 800, 800, 380]}   # steps/s
  ACCEL:          {code: 2, min: 1, max: 200000, default: [1000, 1000, 1000, 500]} # steps/s^2
  MICROSTEP:      {code: 3, min: 1, max: 16, default: [4, 4, 4, 1]}   # informational: A4988 jumpers
  HOMING_SPEED:   {code: 4, min: 1, max: 5000, default: [400, 400, 400, 0]}    # steps/s
  HOMING_PULLOFF: {code: 5, min: 0, max: 5000, default: [40, 40, 40, 0]}       # steps
  HOME_POSITION:  {code: 6, min: -1000000, max: 1000000, default: [0, 0, 0, 0]} # steps at the switch
  MAX_TRAVEL:     {code: 7, min: 1, max: 1000000, default: [20000, 20000, 20000, 0]} # homing seek limit
  DIR_INVERT:     {code: 8, min: 0, max: 1, default: [0, 0, 0, 0]}
  HOMING_DIR:     {code: 9, min: -1, max: 1, default: [-1, -1, -1, 0]}  # 0: no switch, HOME declares HOME_POSITION
  JUNCTION_DV:    {code: 10, min: 0, max: 5000, default: [40, 40, 40, 20]}  # steps/s an axis' speed may jump where two MOVEs meet
  # the spoon's load cell (axis 0 only; the other axes' values are stored and ignored):
  LOAD_TARE:      {code: 11, min: -8388608, max: 8388607, default: [0, 0, 0, 0]}  # HX711 counts at no load
  LOAD_SCALE:     {code: 12, min: 1000, max: 2000000, default: [213850, 213850, 213850, 213850]}  # counts per newton (1 kg cell, 1 mV/V, 5 V, gain 128)
  CONTACT_LIMIT:  {code: 13, min: 500, max: 20000, default: [4000, 4000, 4000, 4000]}  # mN: |load| beyond it latches CONTACT (docs/safety-case.md)

eeprom:
  magic: 0x5242           # "RB"
  layout: 2               # bump when the stored table changes shape (2: the load cell's parameters)

axes: 4
step_tick_hz: 25000      # step timer rate: the fastest step rate of any axis
segment_ticks: 50        # ticks per precomputed segment (2 ms)
move_queue: 8
