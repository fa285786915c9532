/* config.cpp - the configuration table and its range checks (portable). */
#include "config.h"

#ifdef __AVR__
#include <avr/pgmspace.h>
#define FLASH PROGMEM
#define rd32(p) ((int32_t)pgm_read_dword(p))
#else
#define FLASH
#define rd32(p) (*(p))
#endif

int32_t cfg[RBK_CFG_COUNT][RBK_AXES];

struct Range { int32_t lo, hi; };
static const Range ranges[RBK_CFG_COUNT] FLASH = {
    {0, 0},
    {RBK_CFG_MAX_SPEED_MIN, RBK_CFG_MAX_SPEED_MAX},
    {RBK_CFG_ACCEL_MIN, RBK_CFG_ACCEL_MAX},
    {RBK_CFG_MICROSTEP_MIN, RBK_CFG_MICROSTEP_MAX},
    {RBK_CFG_HOMING_SPEED_MIN, RBK_CFG_HOMING_SPEED_MAX},
    {RBK_CFG_HOMING_PULLOFF_MIN, RBK_CFG_HOMING_PULLOFF_MAX},
    {RBK_CFG_HOME_POSITION_MIN, RBK_CFG_HOME_POSITION_MAX},
    {RBK_CFG_MAX_TRAVEL_MIN, RBK_CFG_MAX_TRAVEL_MAX},
    {RBK_CFG_DIR_INVERT_MIN, RBK_CFG_DIR_INVERT_MAX},
    {RBK_CFG_HOMING_DIR_MIN, RBK_CFG_HOMING_DIR_MAX},
};

void config_init(void) {
    static const int32_t all[RBK_CFG_COUNT][RBK_AXES] FLASH = {
        {0, 0, 0, 0},
        RBK_CFG_MAX_SPEED_DEFAULT, RBK_CFG_ACCEL_DEFAULT, RBK_CFG_MICROSTEP_DEFAULT,
        RBK_CFG_HOMING_SPEED_DEFAULT, RBK_CFG_HOMING_PULLOFF_DEFAULT,
        RBK_CFG_HOME_POSITION_DEFAULT, RBK_CFG_MAX_TRAVEL_DEFAULT, RBK_CFG_DIR_INVERT_DEFAULT,
        RBK_CFG_HOMING_DIR_DEFAULT};
    for (uint8_t p = 1; p < RBK_CFG_COUNT; p++)
        for (uint8_t a = 0; a < RBK_AXES; a++) cfg[p][a] = rd32(&all[p][a]);
}

uint8_t config_check(uint8_t param, uint8_t axis, int32_t value) {
    if (param == 0 || param >= RBK_CFG_COUNT || axis >= RBK_AXES) return RBK_ERR_RANGE;
    /* 0 is allowed for the homing parameters of an axis without a switch */
    if ((param == RBK_CFG_HOMING_SPEED || param == RBK_CFG_MAX_TRAVEL) && value == 0) return 0;
    if (value < rd32(&ranges[param].lo) || value > rd32(&ranges[param].hi)) return RBK_ERR_RANGE;
    return 0;
}
