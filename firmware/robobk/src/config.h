/* config.h - run-time configuration (SET_CONFIG/GET_CONFIG), defaults from the protocol file. */
#ifndef ROBOBK_CONFIG_H
#define ROBOBK_CONFIG_H

#include <stdint.h>
#include "protocol_gen.h"

#define FIRMWARE_VERSION 0x0100   /* 1.0 */

/* |MOVE target| limit in steps (RANGE beyond): target - position never overflows. */
#define MOVE_TARGET_MAX 0x3FFFFFFFL

/* cfg[param][axis]; row 0 unused. */
extern int32_t cfg[RBK_CFG_COUNT][RBK_AXES];

void config_init(void);
/* Range check for a parameter value; returns 0 when the value is valid. */
uint8_t config_check(uint8_t param, uint8_t axis, int32_t value);

#endif
