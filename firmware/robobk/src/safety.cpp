/* safety.cpp - see safety.h. */
#include "safety.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include "homing.h"
#include "motion.h"
#include "protocol.h"
#include "protocol_gen.h"
#include "stepper.h"

static volatile uint32_t ms;
static uint32_t last_frame_ms;
static uint8_t alarm;

void safety_init(void) {
    /* Timer2 CTC, prescaler 64, 250 counts: 1 kHz */
    TCCR2A = _BV(WGM21);
    TCCR2B = _BV(CS22);
    OCR2A = 249;
    TIMSK2 = _BV(OCIE2A);
}

/* Millisecond tick: touches only `ms`; ~20 cycles. */
ISR(TIMER2_COMPA_vect) { ms++; }

uint32_t ms_now(void) {
    uint8_t s = SREG;
    cli();
    uint32_t v = ms;
    SREG = s;
    return v;
}

void safety_feed(void) { last_frame_ms = ms_now(); }

uint8_t safety_alarm(void) { return alarm; }

void safety_poll(void) {
    uint32_t now = ms_now();
    if (stepper_enabled() && !stepper_halt && now - last_frame_ms > RBK_WATCHDOG_MS)
        stepper_halt_now(RBK_ALARM_WATCHDOG, 1);
    /* a press of the abort button while another alarm is latched is still reported */
    static uint8_t pin_prev;
    uint8_t pin = stepper_abort_pin();
    uint8_t pressed = pin && !pin_prev;
    pin_prev = pin;
    if (pressed && alarm && alarm != RBK_ALARM_ESTOP_PIN) {
        uint8_t src = RBK_ALARM_ESTOP_PIN;
        protocol_event(RBK_EVT_ESTOP, &src, 1);
    }
    uint8_t h = stepper_halt;
    if (!h || alarm) return;
    alarm = h;
    homing_abort();
    homed_mask = 0;
    motion_resync();
    uint8_t b[18];
    switch (h) {
    case RBK_ALARM_ESTOP_PIN:
    case RBK_ALARM_ESTOP_CMD:
        b[0] = h;
        protocol_event(RBK_EVT_ESTOP, b, 1);
        break;
    case RBK_ALARM_WATCHDOG:
        protocol_event(RBK_EVT_WATCHDOG, b, 0);
        break;
    case RBK_ALARM_LIMIT: {
        int32_t p[RBK_AXES];
        stepper_positions(p);
        b[0] = stepper_limit_mask;
        for (uint8_t i = 0; i < RBK_AXES; i++) put_i32(b + 1 + 4 * i, p[i]);
        protocol_event(RBK_EVT_LIMIT_HIT, b, 17);
        break;
    }
    default:
        b[0] = h;
        protocol_event(RBK_EVT_FAULT, b, 1);
    }
}

uint8_t safety_reset(void) {
    if (stepper_abort_pin()) return RBK_ERR_ALARM;
    if (!alarm && !stepper_halt) return 0;   /* nothing latched: keep the homing */
    alarm = 0;
    homed_mask = 0;
    stepper_clear_halt();
    motion_resync();
    return 0;
}
