/* stepper.cpp - see stepper.h. */
#include "stepper.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <util/atomic.h>
#include "pins.h"
#include "protocol_gen.h"
#include "serial.h"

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
static volatile uint8_t home_mode, home_active, guard, enabled, invert;
/* debounce: a limit input counts as asserted after reading so for LIMIT_TICKS ticks */
#define LIMIT_TICKS (RBK_LIMIT_DEBOUNCE_MS * RBK_STEP_TICK_HZ / 1000)
#if LIMIT_TICKS < 1 || LIMIT_TICKS > 255
#error "limit_debounce_ms must be 1..255 step ticks"
#endif
static uint8_t lim_cnt[3];
static volatile uint8_t lim_state;   /* debounced limit inputs, bit 0..2 = X, Y, Z */

/* 28BYJ-48 two-phase full steps, IN1..IN4 = 1100, 0110, 0011, 1001: the firmware drives IN1
 * and IN2, the 74HC02 makes IN3 = !IN1 and IN4 = !IN2 while the enable line (same port) is
 * low.  Enable and coils change in one PORTB write, so no other coil pattern ever appears. */
static const uint8_t j4b_tab[4] PROGMEM = {_BV(4) | _BV(5), _BV(5), 0, _BV(4)};
static inline uint8_t j4b(uint8_t p) { return pgm_read_byte(&j4b_tab[p]); }

static inline void j4_write(uint8_t p) {
    PORTB = (uint8_t)((PORTB & ~J4B_MASK) | j4b(p));
}

static inline void drivers_off(void) {
    PORTB = (uint8_t)((PORTB | _BV(EN_BIT)) & ~J4B_MASK);   /* EN_PORT is PORTB */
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
    LIMIT_PORT |= LIMIT_MASK;               /* pull-ups: an NC switch holds its input low */
    IN_PORT |= IN_PULLUPS;
    seg_ring.clear();
    /* Timer1 CTC at RBK_STEP_TICK_HZ, no prescaler */
    TCCR1A = 0;
    TCCR1B = _BV(WGM12) | _BV(CS10);
    OCR1A = (uint16_t)(F_CPU / RBK_STEP_TICK_HZ - 1);
    TIMSK1 = _BV(OCIE1A);
}

/*
 * Step tick.  Touches: the segment ring's tail, cur/acc/pos/j4_phase, the step, dir, J4 and
 * enable outputs, stepper_halt/done/limit flags, the limit debounce counters,
 * serial_estop_seen (cleared).  Reads the e-stop input, the limit inputs and
 * serial_estop_seen: an ESTOP frame halts here, within a tick of its last byte, as
 * c_estop would (the protocol answers it later).  Budget: a tick is
 * F_CPU / RBK_STEP_TICK_HZ = 640 cycles; the benchmark measures this body (docs/firmware.md), which must leave the UART ISR
 * and the main loop room.
 */
ISR(TIMER1_COMPA_vect) {
    if (IN_PIN & _BV(ABORT_BIT)) {           /* NC e-stop circuit open: pressed or cut */
        if (enabled) drivers_off();
        if (!stepper_halt) halt_isr(RBK_ALARM_ESTOP_PIN, 1);
        serial_estop_seen = 0;   /* the first cause stays */
        return;
    }
    if (serial_estop_seen) {
        serial_estop_seen = 0;
        if (!stepper_halt) halt_isr(RBK_ALARM_ESTOP_CMD, 1);
        else drivers_off();
        return;
    }
    {
        uint8_t raw = (uint8_t)((LIMIT_PIN >> LIMIT_SHIFT) & 7), lim = 0;
        for (uint8_t i = 0; i < 3; i++) {
            if (raw & (1 << i)) {
                if (lim_cnt[i] < LIMIT_TICKS) lim_cnt[i]++;
                if (lim_cnt[i] >= LIMIT_TICKS) lim |= (uint8_t)(1 << i);
            } else {
                lim_cnt[i] = 0;
            }
        }
        lim_state = lim;
        if (stepper_halt) return;
        if (home_mode == HOME_SEEK) home_active &= (uint8_t)~lim;
        else if (home_mode == HOME_RELEASE) home_active &= raw;
        /* a homed axis' limit input asserted (switch hit, or its wire cut) halts everything,
         * moving or not */
        if (lim & guard) {
            stepper_limit_mask = lim;
            halt_isr(RBK_ALARM_LIMIT, 0);
            return;
        }
    }
    if (!cur_left && seg_ring.empty()) return;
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

void stepper_enable(uint8_t on) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        if (on) {
            PORTB = (uint8_t)((PORTB & ~(J4B_MASK | _BV(EN_BIT))) | j4b(j4_phase));
            enabled = 1;
        } else {
            drivers_off();
        }
    }
}

uint8_t stepper_enabled(void) { return enabled; }

void stepper_halt_now(uint8_t reason, uint8_t off) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        if (!stepper_halt) halt_isr(reason, off);
        else if (off) drivers_off();
    }
}

void stepper_clear_halt(void) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        stepper_halt = 0;
        home_mode = HOME_NONE;
    }
}

void stepper_flush(void) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        seg_ring.tail = seg_ring.head;
        cur_left = 0;
    }
}

uint8_t stepper_busy(void) { return !seg_ring.empty(); }

void stepper_positions(int32_t *out) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        for (uint8_t i = 0; i < RBK_AXES; i++) out[i] = pos[i];
    }
}

void stepper_set_position(uint8_t axis, int32_t value) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { pos[axis] = value; }
}

void stepper_home_mode(uint8_t mode, uint8_t mask) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        home_mode = mode;
        home_active = mask;
    }
}

uint8_t stepper_home_active(void) { return home_active; }

void stepper_set_guard(uint8_t mask) { guard = (uint8_t)(mask & 7); }

uint8_t stepper_limits(void) { return lim_state; }

uint8_t stepper_abort_pin(void) { return (IN_PIN & _BV(ABORT_BIT)) ? 1 : 0; }

void stepper_set_invert(uint8_t mask) { invert = mask; }
