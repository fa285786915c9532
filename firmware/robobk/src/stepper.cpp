/* stepper.cpp - see stepper.h. */
#include "stepper.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include "pins.h"
#include "protocol_gen.h"

SegRing seg_ring;
volatile uint8_t stepper_halt;
volatile uint8_t stepper_done_count;
volatile uint8_t stepper_done_id;
volatile uint8_t stepper_limit_mask;

/* ISR-owned state; the main context touches it only with interrupts off. */
static Segment cur;
static uint8_t cur_left;
static uint8_t acc[RBK_AXES];
static uint8_t j4_phase;
static volatile int32_t pos[RBK_AXES];
static volatile uint8_t home_mode, home_active, hard_mask = 7, enabled, invert;

/* 28BYJ-48 two-phase full steps, IN1..IN4 = 1100, 0110, 0011, 1001 */
static const uint8_t j4b[4] = {_BV(4) | _BV(5), _BV(5), 0, _BV(4)};
static const uint8_t j4c[4] = {0, _BV(3), _BV(3) | _BV(4), _BV(4)};

static inline void j4_write(uint8_t p) {
    PORTB = (uint8_t)((PORTB & ~J4B_MASK) | j4b[p]);
    PORTC = (uint8_t)((PORTC & ~J4C_MASK) | j4c[p]);
}

static inline void drivers_off(void) {
    EN_PORT |= _BV(EN_BIT);
    PORTB &= (uint8_t)~J4B_MASK;
    PORTC &= (uint8_t)~J4C_MASK;
    enabled = 0;
}

static inline void halt_isr(uint8_t reason, uint8_t off) {
    stepper_halt = reason;
    seg_ring.tail = seg_ring.head;
    cur_left = 0;
    STEP_PORT &= (uint8_t)~STEP_MASK;
    if (off) drivers_off();
}

void stepper_init(void) {
    STEP_DDR |= STEP_MASK | DIR_MASK;
    EN_PORT |= _BV(EN_BIT);                 /* disabled before the pin becomes an output */
    EN_DDR |= _BV(EN_BIT);
    DDRB |= J4B_MASK;
    DDRC |= J4C_MASK | _BV(PROBE_BIT);
    LIMIT_PORT |= LIMIT_MASK;               /* pull-ups: switch to GND asserts */
    ABORT_PORT |= _BV(ABORT_BIT);
    seg_ring.clear();
    /* Timer1 CTC at RBK_STEP_TICK_HZ, no prescaler */
    TCCR1A = 0;
    TCCR1B = _BV(WGM12) | _BV(CS10);
    OCR1A = (uint16_t)(F_CPU / RBK_STEP_TICK_HZ - 1);
    TIMSK1 = _BV(OCIE1A);
}

/*
 * Step tick.  Touches: the segment ring's tail, cur/acc/pos/j4_phase, the step, dir, J4 and
 * enable outputs, stepper_halt/done/limit flags.  Reads the abort pin and the limit inputs.
 * Budget: a tick is F_CPU / RBK_STEP_TICK_HZ = 640 cycles; this body takes about 350 cycles
 * on average and 490 at most with four axes stepping, 115 idle (measured by the benchmark
 * through the A5 probe, docs/firmware.md), which leaves the UART ISR and the main loop room.
 */
ISR(TIMER1_COMPA_vect) {
    PROBE_PORT |= _BV(PROBE_BIT);
    if (!(ABORT_PIN & _BV(ABORT_BIT))) {
        if (enabled) drivers_off();
        if (!stepper_halt) halt_isr(RBK_ALARM_ESTOP_PIN, 1);
        goto out;
    }
    if (stepper_halt) goto out;
    {
        uint8_t lim = (uint8_t)((~LIMIT_PIN >> LIMIT_SHIFT) & 7);
        if (home_mode == HOME_SEEK) home_active &= (uint8_t)~lim;
        else if (home_mode == HOME_RELEASE) home_active &= lim;
        if (!cur_left && seg_ring.empty()) goto out;
        /* hard limits: a switch that closes while its axis may move halts everything */
        if (lim & hard_mask) {
            stepper_limit_mask = lim;
            halt_isr(RBK_ALARM_LIMIT, 0);
            goto out;
        }
        if (!cur_left) {
            cur = seg_ring.front();
            cur_left = cur.ticks;
            uint8_t half = (uint8_t)(cur.ticks >> 1);
            acc[0] = acc[1] = acc[2] = acc[3] = half;
            uint8_t d = (uint8_t)(cur.dir ^ invert);
            STEP_PORT = (uint8_t)((STEP_PORT & ~DIR_MASK) | ((d & 7) << DIR_X_BIT));
        }
        uint8_t o = 0;
        const uint8_t n = cur.ticks;
        if ((uint8_t)(acc[0] += cur.steps[0]) >= n) { acc[0] -= n; o |= 1; }
        if ((uint8_t)(acc[1] += cur.steps[1]) >= n) { acc[1] -= n; o |= 2; }
        if ((uint8_t)(acc[2] += cur.steps[2]) >= n) { acc[2] -= n; o |= 4; }
        if ((uint8_t)(acc[3] += cur.steps[3]) >= n) { acc[3] -= n; o |= 8; }
        if (home_mode) o &= (uint8_t)(home_active | 8);
        if (o & 7) {
            STEP_PORT |= (uint8_t)((o & 7) << STEP_X_BIT);
            if (o & 1) pos[0] += (cur.dir & 1) ? -1 : 1;
            if (o & 2) pos[1] += (cur.dir & 2) ? -1 : 1;
            if (o & 4) pos[2] += (cur.dir & 4) ? -1 : 1;
            __builtin_avr_delay_cycles(8);   /* A4988: STEP high >= 1 us */
            STEP_PORT &= (uint8_t)~STEP_MASK;
        }
        if (o & 8) {
            pos[3] += (cur.dir & 8) ? -1 : 1;
            j4_phase = (uint8_t)((j4_phase + (((cur.dir ^ invert) & 8) ? 3 : 1)) & 3);
            if (enabled) j4_write(j4_phase);
        }
        if (--cur_left == 0) {
            if (cur.flags & SEG_END) {
                stepper_done_id = cur.id;
                stepper_done_count++;
            }
            seg_ring.pop();
        }
    }
out:
    PROBE_PORT &= (uint8_t)~_BV(PROBE_BIT);
}

void stepper_enable(uint8_t on) {
    uint8_t s = SREG;
    cli();
    if (on) {
        EN_PORT &= (uint8_t)~_BV(EN_BIT);
        j4_write(j4_phase);
        enabled = 1;
    } else {
        drivers_off();
    }
    SREG = s;
}

uint8_t stepper_enabled(void) { return enabled; }

void stepper_halt_now(uint8_t reason, uint8_t off) {
    uint8_t s = SREG;
    cli();
    if (!stepper_halt) halt_isr(reason, off);
    else if (off) drivers_off();
    SREG = s;
}

void stepper_clear_halt(void) {
    uint8_t s = SREG;
    cli();
    stepper_halt = 0;
    home_mode = HOME_NONE;
    hard_mask = 7;
    SREG = s;
}

void stepper_flush(void) {
    uint8_t s = SREG;
    cli();
    seg_ring.tail = seg_ring.head;
    cur_left = 0;
    SREG = s;
}

uint8_t stepper_busy(void) { return !seg_ring.empty(); }

void stepper_positions(int32_t *out) {
    uint8_t s = SREG;
    cli();
    for (uint8_t i = 0; i < RBK_AXES; i++) out[i] = pos[i];
    SREG = s;
}

void stepper_set_position(uint8_t axis, int32_t value) {
    uint8_t s = SREG;
    cli();
    pos[axis] = value;
    SREG = s;
}

void stepper_home_mode(uint8_t mode, uint8_t mask) {
    uint8_t s = SREG;
    cli();
    home_mode = mode;
    home_active = mask;
    hard_mask = mode ? (uint8_t)(7 & ~mask) : 7;
    SREG = s;
}

uint8_t stepper_home_active(void) { return home_active; }

uint8_t stepper_limits(void) { return (uint8_t)((~LIMIT_PIN >> LIMIT_SHIFT) & 7); }

uint8_t stepper_abort_pin(void) { return !(ABORT_PIN & _BV(ABORT_BIT)); }

void stepper_set_invert(uint8_t mask) { invert = mask; }
