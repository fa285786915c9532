/* firmware.cpp - start-up and the main loop: serial/protocol -> commands; planner -> segments;
 * safety and homing beside them.  Nothing here blocks for long: a STATUS is answered within a
 * loop pass (one segment of planning at most). */
#include "firmware.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include "config.h"
#include "homing.h"
#include "motion.h"
#include "protocol.h"
#include "protocol_gen.h"
#include "safety.h"
#include "serial.h"
#include "stepper.h"

void fw_setup(void) {
    uint8_t cause = MCUSR;
    MCUSR = 0;
    wdt_disable();
    cli();
    config_init();
    stepper_init();
    serial_init(RBK_BAUD);
    safety_init();
    protocol_init();
    motion_config_changed();
    motion_resync();
    homed_mask = 0;   /* after any reset the position is unknown until HOME */
    sei();
    protocol_event(RBK_EVT_BOOT, &cause, 1);
    wdt_enable(WDTO_120MS);   /* a hung main loop resets the MCU: outputs float, drivers off */
}

void fw_loop(void) {
    wdt_reset();
    protocol_poll();
    safety_poll();
    homing_poll();
    if (!homing_active()) motion_poll();
}
