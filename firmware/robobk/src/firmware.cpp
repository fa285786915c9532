/* firmware.cpp - start-up and the main loop: serial/protocol -> commands; planner -> segments;
 * safety, homing and the EEPROM writer beside them; their events go through the outbox.  Nothing here blocks for long: a STATUS is answered within a
 * loop pass (one segment of planning at most). */
#include "firmware.h"
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include "config.h"
#include "homing.h"
#include "loadcell.h"
#include "motion.h"
#include "outbox.h"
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
    config_load();   /* a refused image leaves the defaults; safety_poll latches CONFIG */
    stepper_init();
    serial_init(RBK_BAUD);
    safety_init();
    loadcell_init();
    protocol_init();
    motion_config_changed();
    motion_resync();
    homed_mask = 0;   /* after any reset the position is unknown until HOME */
    sei();
    RbkBootEvent boot = {cause, config_state()};
    OutEvent *o = outbox_push(RBK_EVT_BOOT);
    o->len = rbk_pack_boot_event(o->data, &boot);
    wdt_enable(WDTO_120MS);   /* a hung main loop resets the MCU: outputs float, drivers off */
}

void fw_loop(void) {
    wdt_reset();
    if (protocol_poll(ms_now())) safety_feed();
    stepper_set_guard((uint8_t)(homed_mask & ~homing_axes()));
    safety_poll();
    homing_poll();
    if (!homing_active()) motion_poll();
    config_poll();
}
