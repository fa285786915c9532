/* hx711.h - the HX711 load cell amplifier on two pins, for the simavr harness (see hx711.c). */
#ifndef ROBOBK_SIM_HX711_H
#define ROBOBK_SIM_HX711_H

#include <stdint.h>
#include <simavr/sim_avr.h>

enum { HX_OK, HX_DEAD, HX_STUCK };   /* converting; no data-ready ever; DOUT held low */

typedef struct {
    int32_t value;          /* the bridge's reading in counts (24-bit two's complement) */
    int mode;
    uint64_t samples;       /* conversions that raised data-ready */
    uint64_t reads;         /* complete reads: 24 bits and the 25th pulse */
    uint64_t bad;           /* pulses beyond the 25th, or a read cut by a conversion */
    uint64_t sck_high_max;  /* the longest PD_SCK high pulse, cycles */
    uint64_t powerdowns;    /* PD_SCK held high > 60 us */
    uint64_t last_read;     /* cycle of the last complete read */
} Hx711Stats;

extern Hx711Stats hx711;
/* Attach to `avr`: PD_SCK is an output pin of port `port` bit `sck`; set_dout drives DOUT. */
void hx711_attach(avr_t *avr, char port, int sck, void (*set_dout)(int level));
/* After avr_reset (which drops the cycle timers): the chip keeps converting. */
void hx711_after_reset(void);
void hx711_set_mode(int mode);
void hx711_stats_reset(void);
/* The control commands "hx711 COUNTS" and "hx711_mode ok|dead|stuck": 1 when `cmd` is one of
 * them (the reply line is printed), 0 otherwise. */
int hx711_command(const char *cmd, const char *a1);

#endif
