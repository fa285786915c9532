/* safety.h - millisecond clock, host watchdog and the alarm latch (AVR).
 *
 * Every halt of the step ISR (abort pin, ESTOP, limit, homing failure, host watchdog) is
 * latched here as an alarm: MOVE, HOME and ENABLE are refused until RESET_ALARM, and every
 * joint is then unhomed, so the position is unknown until HOME.
 */
#ifndef ROBOBK_SAFETY_H
#define ROBOBK_SAFETY_H

#include <stdint.h>

void safety_init(void);
uint32_t ms_now(void);
/* A valid frame arrived: feed the host watchdog. */
void safety_feed(void);
/* Latch new halts as alarms, send their events, run the host watchdog. */
void safety_poll(void);
uint8_t safety_alarm(void);
/* RESET_ALARM: 0 on success or an RBK_ERR_* code. */
uint8_t safety_reset(void);

#endif
