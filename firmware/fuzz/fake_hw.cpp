/* fake_hw.cpp - the hardware below the protocol, for fuzzing the firmware on the host.
 *
 * The parser, the protocol layer, the command table, the planner, homing and the
 * configuration are the firmware's own code; below them this file stands in for the
 * step ISR (segments are consumed at once and their steps counted), the UART (the
 * harness fills and drains its buffers) and the load cell (a healthy one reading 0 mN);
 * safety.cpp runs as it is, on fake timer registers.
 */
#include <string.h>
#include "config.h"
#include "fake_hw.h"
#include "homing.h"
#include "loadcell.h"
#include "motion.h"
#include "protocol.h"
#include "safety.h"
#include "serial.h"
#include "stepper.h"

volatile uint8_t stepper_halt;
SegRing seg_ring;
volatile uint8_t stepper_done_count, stepper_done_id, stepper_limit_mask;

FakeHw hw;
uint8_t fake_eeprom[1024];

static uint8_t enabled, home_mode, home_mask, invert;
static int32_t pos[RBK_AXES];

void fake_reset(void) {
    memset(&hw, 0, sizeof hw);
    memset(fake_eeprom, 0xFF, sizeof fake_eeprom);   /* erased, as simavr starts */
    stepper_halt = 0;
    seg_ring.clear();
    stepper_done_count = stepper_done_id = stepper_limit_mask = 0;
    enabled = home_mode = home_mask = invert = 0;
    memset(pos, 0, sizeof pos);
}

/* the step ISR: every pending segment runs at once */
void fake_run_steps(void) {
    while (!seg_ring.empty()) {
        Segment &s = seg_ring.front();
        for (uint8_t i = 0; i < RBK_AXES; i++) {
            if (!enabled || stepper_halt) break;
            pos[i] += (s.dir & (1 << i)) ? -(int32_t)s.steps[i] : (int32_t)s.steps[i];
            hw.steps += s.steps[i];
        }
        if (s.flags & SEG_END) {
            stepper_done_id = s.id;
            stepper_done_count++;
        }
        seg_ring.pop();
    }
}

void stepper_init(void) {}
void stepper_enable(uint8_t on) { enabled = on; }
uint8_t stepper_enabled(void) { return enabled; }
void stepper_halt_now(uint8_t reason, uint8_t drivers_off) {
    stepper_halt = reason;
    seg_ring.clear();
    if (drivers_off) enabled = 0;
}
void stepper_clear_halt(void) { stepper_halt = 0; }
void stepper_flush(void) { seg_ring.clear(); }
uint8_t stepper_busy(void) { return !seg_ring.empty(); }
void stepper_positions(int32_t *out) { memcpy(out, pos, sizeof pos); }
void stepper_set_position(uint8_t axis, int32_t value) { if (axis < RBK_AXES) pos[axis] = value; }
void stepper_home_mode(uint8_t mode, uint8_t mask) { home_mode = mode; home_mask = mask; }
uint8_t stepper_home_active(void) { return 0; }   /* every switch found at once */
uint8_t stepper_limits(void) { return 0; }
void stepper_set_guard(uint8_t) {}
uint8_t stepper_abort_pin(void) { return hw.abort_pin; }
void stepper_set_invert(uint8_t mask) { invert = mask; }

/* the registers safety.cpp sets up (its timer ISR is called by fake_tick_ms) */
volatile uint8_t SREG, TCCR2A, TCCR2B, OCR2A, TIMSK2, PORTC;
/* the inputs safety.cpp reads: contactor feedback high (motor power on), buttons released */
volatile uint8_t PINC = (1 << 5) | (1 << 1) | (1 << 2);

extern "C" void TIMER2_COMPA_vect(void);
void fake_tick_ms(uint32_t n) {
    while (n--) TIMER2_COMPA_vect();
}

/* the load cell: a healthy amplifier with nothing on the spoon, a sample every pass */
void loadcell_init(void) {}
uint8_t loadcell_poll(uint32_t) { return 1; }
int16_t loadcell_mn(void) { return 0; }
uint8_t loadcell_seq(void) { return 0; }
uint8_t loadcell_health(void) { return LOADCELL_OK; }

/* the UART */
void serial_init(uint32_t) {}
int16_t serial_read(void) {
    if (hw.rx_pos >= hw.rx_len) return -1;
    return hw.rx[hw.rx_pos++];
}
void serial_write(const uint8_t *data, uint8_t n) {
    for (uint8_t i = 0; i < n; i++)
        if (hw.tx_len < sizeof hw.tx) hw.tx[hw.tx_len++] = data[i];
}
uint8_t serial_rx_overruns(void) { return 0; }

void fake_boot(const uint8_t *rx, size_t rx_len) {
    fake_reset();
    config_init();
    homing_abort();
    homed_mask = 0;
    safety_reset();
    safety_feed();
    motion_config_changed();
    motion_resync();
    protocol_init();
    hw.rx = rx;
    hw.rx_len = rx_len;
}

void fake_run(size_t ms) {
    for (size_t pass = 0; pass < ms; pass++) {
        if (protocol_poll(ms_now())) safety_feed();
        safety_poll();
        homing_poll();
        motion_poll();
        fake_run_steps();
        fake_tick_ms(1);
    }
}
