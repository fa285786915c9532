/* pins.h - Arduino Uno + CNC Shield V3 pin map (see firmware/README.md for the wiring).
 *
 * X/Y/Z step D2/D3/D4 (PD2..PD4), dir D5/D6/D7 (PD5..PD7), enable D8 (PB0, active low).
 * Fail-safe inputs, each wired normally closed to GND with the internal pull-up, so a pressed
 * switch and a cut wire both read high (asserted): limits X/Y/Z D9/D10/D11 (PB1..PB3), the
 * e-stop circuit A0 (PC0).  Buttons (normally open to GND, low = pressed): hold A1 (PC1),
 * resume A2 (PC2).  Motor-power contactor feedback A5 (PC5): its auxiliary NC contact to GND,
 * so low = contactor released (motor power off), high = energised (or the wire cut).
 * Joint 4 (28BYJ-48 on a ULN2003) moved off the seed's pins 9-11, which are the shield's
 * limit inputs: IN1 D12 (PB4), IN2 D13 (PB5); IN3 and IN4 are their complements, made by a
 * 74HC02 gated by the enable line (IN3 = NOR(D12, D8), IN4 = NOR(D13, D8)): two-phase full
 * steps always have IN3 = !IN1 and IN4 = !IN2, and with the drivers disabled (D8 high) both
 * gates give 0.  That frees A3 and A4 for the spoon's load cell amplifier (HX711): DOUT on
 * A3 (PC3, input with pull-up: an unplugged amplifier reads "not ready" for good), PD_SCK on
 * A4 (PC4, output, low at rest).
 */
#ifndef ROBOBK_PINS_H
#define ROBOBK_PINS_H

#define STEP_PORT   PORTD
#define STEP_DDR    DDRD
#define STEP_X_BIT  2
#define STEP_Y_BIT  3
#define STEP_Z_BIT  4
#define STEP_MASK   ((1 << STEP_X_BIT) | (1 << STEP_Y_BIT) | (1 << STEP_Z_BIT))
#define DIR_X_BIT   5
#define DIR_Y_BIT   6
#define DIR_Z_BIT   7
#define DIR_MASK    ((1 << DIR_X_BIT) | (1 << DIR_Y_BIT) | (1 << DIR_Z_BIT))
#define DIR_PORT    STEP_PORT    /* step and dir share PORTD */

#define EN_PORT     PORTB
#define EN_DDR      DDRB
#define EN_BIT      0

#define LIMIT_PIN   PINB
#define LIMIT_PORT  PORTB
#define LIMIT_SHIFT 1            /* PB1..PB3 = X, Y, Z; high = asserted (NC switch open) */
#define LIMIT_MASK  (7 << LIMIT_SHIFT)

#define IN_PIN      PINC
#define IN_PORT     PORTC
#define ABORT_BIT   0            /* A0: e-stop circuit, high = open = stop */
#define HOLD_BIT    1            /* A1: hold button, low = pressed */
#define RESUME_BIT  2            /* A2: resume button, low = pressed */
#define POWER_BIT   5            /* A5: contactor feedback, high = motor power on */
#define IN_PULLUPS  ((1 << ABORT_BIT) | (1 << HOLD_BIT) | (1 << RESUME_BIT) | (1 << POWER_BIT))

#define J4B_PORT    EN_PORT      /* with the enable line: one PORTB write (stepper.cpp) */
#define J4B_IN1_BIT 4
#define J4B_IN2_BIT 5
#define J4B_MASK    ((1 << J4B_IN1_BIT) | (1 << J4B_IN2_BIT))   /* IN1 D12 = PB4, IN2 D13 = PB5 (IN3, IN4: 74HC02) */

#define HX_PORT     PORTC
#define HX_PIN      PINC
#define HX_DDR      DDRC
#define HX_DOUT_BIT 3            /* A3: HX711 DOUT, low = a sample is ready */
#define HX_SCK_BIT  4            /* A4: HX711 PD_SCK; high > 60 us powers the chip down */

#endif
