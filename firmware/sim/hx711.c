/*
 * hx711.c - the HX711 24-bit bridge ADC as the firmware sees it on DOUT and PD_SCK.
 *
 * The chip converts at 80 Hz (RBK_LOADCELL_HZ).  At the end of a conversion it latches the
 * value (24-bit two's complement of hx711.value) and pulls DOUT low: data ready.  Each rising
 * edge of PD_SCK shifts the next bit out on DOUT, MSB first; the 25th rising edge pulls DOUT
 * high again (channel A, gain 128 for the next conversion; 26 or 27 pulses would select
 * another gain and are counted as bad).  A PD_SCK held high for more than 60 us powers the
 * chip down; when it goes low again the chip resets and its output settles for 4
 * conversions before the next data-ready (the datasheet's 50 ms at 80 Hz).  Modes: HX_DEAD
 * (unplugged or unpowered: DOUT stays high, as the firmware's pull-up holds it) and
 * HX_STUCK (DOUT shorted to GND).
 */
#include "hx711.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <simavr/avr_ioport.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_irq.h>

#include "../robobk/src/protocol_gen.h"

#define PERIOD (RBK_F_CPU / RBK_LOADCELL_HZ)
#define POWERDOWN_CYCLES (RBK_F_CPU / 1000000 * 60)
#define SETTLE_CONVERSIONS 4

Hx711Stats hx711;
static avr_t *avr;
static void (*dout)(int);
static int sck, ready, pulses, settle, asleep, level = -1;
static uint32_t latched;
static uint64_t sck_rise;

static void drive(int v) {
    if (hx711.mode == HX_STUCK) v = 0;
    else if (hx711.mode == HX_DEAD) v = 1;
    if (v != level) {
        level = v;
        dout(v);
    }
}

static avr_cycle_count_t convert(avr_t *a, avr_cycle_count_t when, void *param) {
    (void)a; (void)param;
    if (sck && !asleep && avr->cycle - sck_rise > POWERDOWN_CYCLES) asleep = 1;
    if (asleep || hx711.mode == HX_DEAD) {
        drive(1);
        return when + PERIOD;
    }
    if (settle > 0) {
        settle--;
        return when + PERIOD;
    }
    if (pulses > 0 && pulses < 25) hx711.bad++;   /* a read cut by the next conversion */
    latched = (uint32_t)hx711.value & 0xFFFFFF;
    pulses = 0;
    ready = 1;
    hx711.samples++;
    drive(0);
    return when + PERIOD;
}

static void on_sck(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    int v = value ? 1 : 0;
    if (v == sck) return;
    sck = v;
    if (v) {
        sck_rise = avr->cycle;
        if (asleep) return;
        if (!ready) {
            if (pulses >= 25) hx711.bad++;   /* a 26th/27th pulse: another gain */
            return;
        }
        pulses++;
        if (pulses <= 24) {
            drive((latched >> (24 - pulses)) & 1);
        } else {
            ready = 0;
            hx711.reads++;
            hx711.last_read = avr->cycle;
            drive(1);
        }
        return;
    }
    uint64_t high = avr->cycle - sck_rise;
    if (high > hx711.sck_high_max) hx711.sck_high_max = high;
    if (high > POWERDOWN_CYCLES) asleep = 1;
    if (asleep) {            /* PD_SCK low again: power up, reset, settle */
        asleep = 0;
        hx711.powerdowns++;
        ready = 0;
        pulses = 0;
        settle = SETTLE_CONVERSIONS;
        drive(1);
    }
}

void hx711_attach(avr_t *a, char port, int bit, void (*set_dout)(int level)) {
    avr = a;
    dout = set_dout;
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit), on_sck, NULL);
    drive(1);
    hx711_after_reset();
}

void hx711_after_reset(void) {
    int v = level;
    level = -1;              /* the reset cleared the pin: drive it again */
    drive(v < 0 ? 1 : v);
    avr_cycle_timer_register(avr, PERIOD, convert, NULL);
}

void hx711_set_mode(int mode) {
    hx711.mode = mode;
    if (mode == HX_OK) drive(ready ? 0 : 1);
    else drive(1);
}

void hx711_stats_reset(void) {
    hx711.bad = hx711.sck_high_max = 0;
}

int hx711_command(const char *cmd, const char *a1) {
    if (!a1 || (strcmp(cmd, "hx711") && strcmp(cmd, "hx711_mode"))) return 0;
    if (!strcmp(cmd, "hx711")) {
        long v = strtol(a1, NULL, 0);
        if (v < -0x800000L || v > 0x7FFFFFL) {
            printf("err hx711 counts out of the 24-bit range: %s\n", a1);
            return 1;
        }
        hx711.value = (int32_t)v;
    } else {
        int m = !strcmp(a1, "ok") ? HX_OK : !strcmp(a1, "dead") ? HX_DEAD
                : !strcmp(a1, "stuck") ? HX_STUCK : -1;
        if (m < 0) {
            printf("err hx711_mode ok|dead|stuck, found %s\n", a1);
            return 1;
        }
        hx711_set_mode(m);
    }
    printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    return 1;
}
