/* loadcell.h - the spoon's load cell: a bar cell under the spoon mount and an HX711 (AVR).
 *
 * The HX711 runs at its 80 Hz rate; when DOUT goes low a sample is ready and loadcell_poll
 * (main loop) clocks its 24 bits out, plus one pulse that keeps channel A at gain 128.  Each
 * PD_SCK high pulse is made with interrupts masked (about 0.4 us), so no interrupt can
 * stretch it towards the chip's 60 us power-down; between pulses interrupts run, and the step
 * ISR is delayed by at most one pulse.  The sample becomes a force in mN with LOAD_TARE and
 * LOAD_SCALE (configuration, axis 0); safety.cpp latches CONTACT when |force| exceeds
 * CONTACT_LIMIT and LOADCELL when the amplifier is dead: no data-ready for
 * RBK_LOADCELL_TIMEOUT_MS, DOUT still low after the 25th pulse (stuck), or a saturated
 * reading (a broken bridge wire drives the input to a rail).  A dead cell reads 0 mN and a
 * frozen load_seq, never a plausible value.
 */
#ifndef ROBOBK_LOADCELL_H
#define ROBOBK_LOADCELL_H

#include <stdint.h>

enum LoadcellHealth { LOADCELL_OK = 0, LOADCELL_SILENT, LOADCELL_STUCK, LOADCELL_SATURATED };

void loadcell_init(void);
/* Read a sample if one is ready; returns 1 when a new sample arrived. */
uint8_t loadcell_poll(uint32_t now_ms);
int16_t loadcell_mn(void);       /* the last sample, mN, tared; positive = pressing down */
uint8_t loadcell_seq(void);      /* counts the samples (wraps) */
uint8_t loadcell_health(void);   /* a LoadcellHealth */
/* Counts -> mN, rounded towards zero, clamped to +-32767 (portable). */
int16_t loadcell_to_mn(int32_t raw, int32_t tare, int32_t scale);

#endif
