/* safety.cpp - see safety.h. */
#include "safety.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>
#include "config.h"
#include "homing.h"
#include "loadcell.h"
#include "motion.h"
#include "outbox.h"
#include "pins.h"
#include "protocol_gen.h"
#include "stepper.h"

static volatile uint32_t ms;
static uint32_t last_frame_ms;
static uint8_t alarm;
static uint8_t contactor_bad;    /* the feedback disagrees with the e-stop circuit right now */
static uint32_t contactor_since;
static uint8_t buttons, button_cnt[2];
static uint8_t contact;          /* |load| beyond CONTACT_LIMIT in the last sample */
static uint8_t lc_reported;      /* LOADCELL reported for the current failure */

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
    uint32_t v;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = ms; }
    return v;
}

void safety_feed(void) { last_frame_ms = ms_now(); }

uint8_t safety_alarm(void) { return alarm; }

static void queue_alarm_event(uint8_t h) {
    switch (h) {
    case RBK_ALARM_ESTOP_PIN:
    case RBK_ALARM_ESTOP_CMD: {
        RbkEstopEvent e = {h};
        OutEvent *o = outbox_push(RBK_EVT_ESTOP);
        o->len = rbk_pack_estop_event(o->data, &e);
        break;
    }
    case RBK_ALARM_WATCHDOG:
        outbox_push(RBK_EVT_WATCHDOG);
        break;
    case RBK_ALARM_LIMIT: {
        RbkLimitHitEvent e;
        e.mask = stepper_limit_mask;
        stepper_positions(e.pos);
        OutEvent *o = outbox_push(RBK_EVT_LIMIT_HIT);
        o->len = rbk_pack_limit_hit_event(o->data, &e);
        break;
    }
    default: {
        RbkFaultEvent e = {h};
        OutEvent *o = outbox_push(RBK_EVT_FAULT);
        o->len = rbk_pack_fault_event(o->data, &e);
    }
    }
}

void safety_latch(uint8_t code) {
    if (alarm) return;
    if (!stepper_halt) stepper_halt_now(code, 1);
    alarm = stepper_halt;
    homing_abort();
    homed_mask = 0;
    motion_resync();
    queue_alarm_event(alarm);
}

/* The contactor's feedback must follow the e-stop circuit: power off while it is open, on
 * while it is closed.  A disagreement longer than the contactor's settle time is a welded or
 * dropped-out contactor, or a cut feedback wire: latched, and RESET_ALARM is refused while
 * it lasts. */
static void check_contactor(uint32_t now) {
    uint8_t power = (IN_PIN & _BV(POWER_BIT)) ? 1 : 0;
    uint8_t bad = power == stepper_abort_pin();
    if (!bad) {
        contactor_bad = 0;
        return;
    }
    if (!contactor_bad) {
        contactor_bad = 1;
        contactor_since = now;
        return;
    }
    if (contactor_bad == 1 && now - contactor_since > RBK_CONTACTOR_SETTLE_MS) {
        contactor_bad = 2;   /* reported once per disagreement */
        if (alarm) queue_alarm_event(RBK_ALARM_CONTACTOR);
        else safety_latch(RBK_ALARM_CONTACTOR);
    }
}

/* The spoon's load cell: a force beyond CONTACT_LIMIT halts the steps and turns the drivers
 * off at once (within the pass that reads the sample), latched as CONTACT; a dead amplifier
 * latches LOADCELL.  Both refuse RESET_ALARM while they last; with another alarm latched
 * they are still reported (once per episode). */
static void check_loadcell(uint32_t now) {
    uint8_t fresh = loadcell_poll(now);
    if (loadcell_health() != LOADCELL_OK) {
        contact = 0;
        if (lc_reported) return;
        lc_reported = 1;
        if (alarm) queue_alarm_event(RBK_ALARM_LOADCELL);
        else safety_latch(RBK_ALARM_LOADCELL);
        return;
    }
    lc_reported = 0;
    if (!fresh) return;
    int16_t f = loadcell_mn();
    uint8_t over = (f < 0 ? -(int32_t)f : f) > cfg[RBK_CFG_CONTACT_LIMIT][0];
    if (over && !contact) {
        stepper_halt_now(RBK_ALARM_CONTACT, 1);   /* drivers off even under another alarm */
        if (alarm) queue_alarm_event(RBK_ALARM_CONTACT);
        else safety_latch(RBK_ALARM_CONTACT);
    }
    contact = over;
}

/* Hold (A1) and resume (A2): debounced presses become HOLD and RESUME events. */
static void check_buttons(void) {
    static uint32_t last;
    uint32_t now = ms_now();
    if (now == last) return;
    last = now;
    for (uint8_t i = 0; i < 2; i++) {
        uint8_t bit = i ? RESUME_BIT : HOLD_BIT;
        uint8_t down = (IN_PIN & _BV(bit)) ? 0 : 1;
        uint8_t was = (buttons >> i) & 1;
        if (down == was) {
            button_cnt[i] = 0;
            continue;
        }
        if (++button_cnt[i] < RBK_INPUT_DEBOUNCE_MS) continue;
        button_cnt[i] = 0;
        buttons ^= (uint8_t)(1 << i);
        if (down) outbox_push(i ? RBK_EVT_RESUME : RBK_EVT_HOLD);
    }
}

uint8_t safety_input_flags(void) {
    return (uint8_t)(((IN_PIN & _BV(POWER_BIT)) ? RBK_FLAG_POWER : 0) |
                     ((buttons & 1) ? RBK_FLAG_HOLD : 0) | ((buttons & 2) ? RBK_FLAG_RESUME : 0));
}

void safety_poll(void) {
    uint32_t now = ms_now();
    if (stepper_enabled() && !stepper_halt && now - last_frame_ms > RBK_WATCHDOG_MS)
        stepper_halt_now(RBK_ALARM_WATCHDOG, 1);
    /* a press of the e-stop while another alarm is latched is still reported */
    static uint8_t pin_prev;
    uint8_t pin = stepper_abort_pin();
    uint8_t pressed = pin && !pin_prev;
    pin_prev = pin;
    if (pressed && alarm && alarm != RBK_ALARM_ESTOP_PIN) queue_alarm_event(RBK_ALARM_ESTOP_PIN);
    check_contactor(now);
    check_loadcell(now);
    check_buttons();
    if (config_state() == RBK_CONFIG_CORRUPT || config_state() == RBK_CONFIG_FOREIGN)
        safety_latch(RBK_ALARM_CONFIG);
    if (stepper_halt && !alarm) safety_latch(stepper_halt);
}

uint8_t safety_reset(void) {
    if (stepper_abort_pin() || contactor_bad == 2) return RBK_ERR_ALARM;
    if (contact || loadcell_health() != LOADCELL_OK) return RBK_ERR_ALARM;
    if (config_state() == RBK_CONFIG_CORRUPT || config_state() == RBK_CONFIG_FOREIGN)
        return RBK_ERR_ALARM;   /* SAVE_CONFIG a valid configuration first */
    if (!alarm && !stepper_halt) return 0;   /* nothing latched: keep the homing */
    alarm = 0;
    homed_mask = 0;
    stepper_clear_halt();
    motion_resync();
    return 0;
}
