/* pins.h - Arduino Uno + CNC Shield V3 pin map (see firmware/README.md for the wiring).
 *
 * X/Y/Z step D2/D3/D4 (PD2..PD4), dir D5/D6/D7 (PD5..PD7), enable D8 (PB0, active low),
 * limits X/Y/Z D9/D10/D11 (PB1..PB3, pull-up, switch to GND = asserted), abort A0 (PC0,
 * pull-up, low = abort).  Joint 4 (28BYJ-48 on a ULN2003) moved off the seed's pins 9-11,
 * which are the shield's limit inputs: IN1 D12 (PB4), IN2 D13 (PB5), IN3 A3 (PC3), IN4 A4 (PC4).
 * A5 (PC5) is the ISR probe: high while the step interrupt runs (scope or simulator).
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

#define EN_PORT     PORTB
#define EN_DDR      DDRB
#define EN_BIT      0

#define LIMIT_PIN   PINB
#define LIMIT_PORT  PORTB
#define LIMIT_SHIFT 1            /* PB1..PB3 = X, Y, Z */
#define LIMIT_MASK  (7 << LIMIT_SHIFT)

#define ABORT_PIN   PINC
#define ABORT_PORT  PORTC
#define ABORT_BIT   0            /* A0 */

#define J4B_MASK    ((1 << 4) | (1 << 5))   /* IN1 D12 = PB4, IN2 D13 = PB5 */
#define J4C_MASK    ((1 << 3) | (1 << 4))   /* IN3 A3 = PC3, IN4 A4 = PC4 */

#define PROBE_PORT  PORTC
#define PROBE_BIT   5            /* A5 */

#endif
