/* loadcell.cpp - see loadcell.h. */
#include "loadcell.h"
#include <avr/io.h>
#include "config.h"
#include "pins.h"
#include "protocol_gen.h"

#define HX_MAX 0x7FFFFFL
#define HX_MIN (-0x800000L)

static int16_t mn;
static uint8_t seq, health;
static uint16_t last_ms;          /* ms of the last sample, mod 2^16 (intervals << 65 s) */

void loadcell_init(void) {
    HX_PORT &= (uint8_t)~_BV(HX_SCK_BIT);   /* PD_SCK low: the chip converts */
    HX_DDR |= _BV(HX_SCK_BIT);
    HX_DDR &= (uint8_t)~_BV(HX_DOUT_BIT);
    HX_PORT |= _BV(HX_DOUT_BIT);             /* pull-up: an unplugged DOUT reads "not ready" */
}

int16_t loadcell_to_mn(int32_t raw, int32_t tare, int32_t scale) {
    int32_t d = raw - tare;                  /* |d| < 2^25: no overflow */
    int32_t q = d / scale, r = d % scale;    /* |r| < scale <= 2e6: r * 1000 fits */
    if (q > 32 || q < -32) return q > 0 ? 32767 : -32767;
    int32_t v = q * 1000 + r * 1000 / scale;
    if (v > 32767) return 32767;
    if (v < -32767) return -32767;
    return (int16_t)v;
}

/* One PD_SCK pulse; returns DOUT after it.  Interrupts are masked only while the clock is
 * high (~7 cycles), so the pulse never outlasts 60 us whatever the interrupts do. */
static inline uint8_t pulse(void) {
    uint8_t sreg = SREG;
    __asm__ __volatile__("cli" ::: "memory");
    HX_PORT |= _BV(HX_SCK_BIT);
    __builtin_avr_delay_cycles(4);           /* >= 0.2 us high; DOUT valid 0.1 us after the edge */
    HX_PORT &= (uint8_t)~_BV(HX_SCK_BIT);
    SREG = sreg;
    return (HX_PIN >> HX_DOUT_BIT) & 1;
}

uint8_t loadcell_poll(uint32_t now) {
    if (HX_PIN & _BV(HX_DOUT_BIT)) {         /* not ready */
        if (now > RBK_LOADCELL_STARTUP_MS && (uint16_t)((uint16_t)now - last_ms) > RBK_LOADCELL_TIMEOUT_MS) {
            health = LOADCELL_SILENT;
            mn = 0;
        }
        return 0;
    }
    uint32_t v = 0;
    for (uint8_t i = 0; i < 24; i++) v = (v << 1) | pulse();
    uint8_t after = pulse();                 /* 25th: channel A, gain 128 next; DOUT goes high */
    int32_t raw = (v & 0x800000UL) ? (int32_t)(v | 0xFF000000UL) : (int32_t)v;
    if (!after) {
        health = LOADCELL_STUCK;             /* a DOUT held low reads "ready" and zeros forever */
        mn = 0;
        return 0;
    }
    if (raw == HX_MAX || raw == HX_MIN) {
        health = LOADCELL_SATURATED;
        mn = 0;
        return 0;
    }
    last_ms = (uint16_t)now;
    health = LOADCELL_OK;
    mn = loadcell_to_mn(raw, cfg[RBK_CFG_LOAD_TARE][0], cfg[RBK_CFG_LOAD_SCALE][0]);
    seq++;
    return 1;
}

int16_t loadcell_mn(void) { return mn; }
uint8_t loadcell_seq(void) { return seq; }
uint8_t loadcell_health(void) { return health; }
