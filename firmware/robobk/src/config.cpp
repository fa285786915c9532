/* config.cpp - the configuration table, its range checks and its EEPROM image (portable). */
#include "config.h"
#include "frame.h"   /* crc16_update */

#ifdef __AVR__
#include <avr/pgmspace.h>
#define FLASH PROGMEM
#define rd32(p) ((int32_t)pgm_read_dword(p))
#else
#define FLASH
#define rd32(p) (*(p))
#endif

int32_t cfg[RBK_CFG_COUNT][RBK_AXES];
static uint8_t state = RBK_CONFIG_BLANK;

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
    {RBK_CFG_JUNCTION_DV_MIN, RBK_CFG_JUNCTION_DV_MAX},
    {RBK_CFG_LOAD_TARE_MIN, RBK_CFG_LOAD_TARE_MAX},
    {RBK_CFG_LOAD_SCALE_MIN, RBK_CFG_LOAD_SCALE_MAX},
    {RBK_CFG_CONTACT_LIMIT_MIN, RBK_CFG_CONTACT_LIMIT_MAX},
};

void config_init(void) {
    static const int32_t all[RBK_CFG_COUNT][RBK_AXES] FLASH = {
        {0, 0, 0, 0},
        RBK_CFG_MAX_SPEED_DEFAULT, RBK_CFG_ACCEL_DEFAULT, RBK_CFG_MICROSTEP_DEFAULT,
        RBK_CFG_HOMING_SPEED_DEFAULT, RBK_CFG_HOMING_PULLOFF_DEFAULT,
        RBK_CFG_HOME_POSITION_DEFAULT, RBK_CFG_MAX_TRAVEL_DEFAULT, RBK_CFG_DIR_INVERT_DEFAULT,
        RBK_CFG_HOMING_DIR_DEFAULT, RBK_CFG_JUNCTION_DV_DEFAULT, RBK_CFG_LOAD_TARE_DEFAULT,
        RBK_CFG_LOAD_SCALE_DEFAULT, RBK_CFG_CONTACT_LIMIT_DEFAULT};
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

static uint8_t body_byte(uint16_t i) {
    switch (i) {
    case 0: return (uint8_t)(RBK_EEPROM_MAGIC & 0xFF);
    case 1: return (uint8_t)(RBK_EEPROM_MAGIC >> 8);
    case 2: return RBK_EEPROM_LAYOUT;
    case 3: return CONFIG_VALUES;
    }
    uint16_t k = (uint16_t)((i - 4) / 4);
    uint32_t v = (uint32_t)cfg[1 + k / RBK_AXES][k % RBK_AXES];
    return (uint8_t)(v >> (8 * ((i - 4) % 4)));
}

static uint16_t crc_of(uint8_t (*rd)(uint16_t)) {
    uint16_t crc = RBK_CRC_INIT;   /* the frames' CRC */
    for (uint16_t i = 0; i < CONFIG_IMAGE_LEN - 2; i++) crc = crc16_update(crc, rd(i));
    return crc;
}

uint8_t config_image_byte(uint16_t i) {
    if (i < CONFIG_IMAGE_LEN - 2) return body_byte(i);
    uint16_t crc = crc_of(body_byte);
    return i == CONFIG_IMAGE_LEN - 2 ? (uint8_t)(crc >> 8) : (uint8_t)crc;
}

uint8_t config_parse(uint8_t (*rd)(uint16_t)) {
    uint8_t h[4] = {rd(0), rd(1), rd(2), rd(3)};
    if (h[0] == 0xFF && h[1] == 0xFF && h[2] == 0xFF && h[3] == 0xFF) return RBK_CONFIG_BLANK;
    if (h[0] != (RBK_EEPROM_MAGIC & 0xFF) || h[1] != (RBK_EEPROM_MAGIC >> 8) ||
        h[2] != RBK_EEPROM_LAYOUT || h[3] != CONFIG_VALUES)
        return RBK_CONFIG_FOREIGN;
    uint16_t crc = crc_of(rd);
    if (crc != (uint16_t)((rd(CONFIG_IMAGE_LEN - 2) << 8) | rd(CONFIG_IMAGE_LEN - 1)))
        return RBK_CONFIG_CORRUPT;
    int32_t v[RBK_CFG_COUNT][RBK_AXES];
    for (uint16_t k = 0; k < CONFIG_VALUES; k++) {
        uint16_t at = (uint16_t)(4 + 4 * k);
        int32_t x = (int32_t)((uint32_t)rd(at) | ((uint32_t)rd(at + 1) << 8) |
                              ((uint32_t)rd(at + 2) << 16) | ((uint32_t)rd(at + 3) << 24));
        uint8_t p = (uint8_t)(1 + k / RBK_AXES), a = (uint8_t)(k % RBK_AXES);
        if (config_check(p, a, x)) return RBK_CONFIG_CORRUPT;
        v[p][a] = x;
    }
    for (uint8_t p = 1; p < RBK_CFG_COUNT; p++)
        for (uint8_t a = 0; a < RBK_AXES; a++) cfg[p][a] = v[p][a];
    return RBK_CONFIG_VALID;
}

uint8_t config_state(void) { return state; }
void config_set_state(uint8_t s) { state = s; }
