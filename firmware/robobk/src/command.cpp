/* command.cpp - see command.h.  One handler per command, looked up in a table. */
#include "command.h"
#include "config.h"
#include "homing.h"
#include "loadcell.h"
#include "motion.h"
#include "protocol_gen.h"
#include "safety.h"
#include "stepper.h"

#ifdef __AVR__
#include <avr/pgmspace.h>
#define FLASH PROGMEM
#else
#include <string.h>
#define FLASH
#define memcpy_P memcpy
#endif

typedef uint8_t (*Handler)(const uint8_t *a, uint8_t *out, uint8_t *out_len);

struct Entry {
    uint8_t code;
    uint8_t args_len;
    Handler fn;
};

static uint8_t state_now(void) {
    if (safety_alarm() || stepper_halt) return RBK_STATE_ALARM;
    if (homing_active()) return RBK_STATE_HOMING;
    if (motion_busy()) return RBK_STATE_MOVING;
    if (!stepper_enabled()) return RBK_STATE_DISABLED;
    return RBK_STATE_IDLE;
}

static uint8_t can_move(void) {
    if (safety_alarm() || stepper_halt) return RBK_ERR_ALARM;
    if (!stepper_enabled()) return RBK_ERR_DISABLED;
    if (homing_active()) return RBK_ERR_BUSY;
    return 0;
}

static uint8_t c_ping(const uint8_t *, uint8_t *o, uint8_t *n) {
    RbkPingReply r = {RBK_PROTOCOL_VERSION, FIRMWARE_VERSION, (uint16_t)RBK_STEP_TICK_HZ,
                      RBK_PROTOCOL_HASH};
    *n = rbk_pack_ping_reply(o, &r);
    return 0;
}

static uint8_t c_status(const uint8_t *, uint8_t *o, uint8_t *n) {
    RbkStatusReply r;
    stepper_positions(r.pos);
    r.state = state_now();
    r.alarm = safety_alarm() ? safety_alarm() : stepper_halt;
    r.homed = homed_mask;
    r.flags = (uint8_t)((stepper_enabled() ? RBK_FLAG_ENABLED : 0) |
                        (stepper_abort_pin() ? RBK_FLAG_ESTOP_PIN : 0) | (stepper_limits() << 2) |
                        safety_input_flags());
    r.queue = planner.depth();
    r.free = (uint8_t)(RBK_MOVE_QUEUE - planner.q_count);
    r.load_mn = loadcell_mn();
    r.load_seq = loadcell_seq();
    *n = rbk_pack_status_reply(o, &r);
    return 0;
}

static uint8_t c_home(const uint8_t *a, uint8_t *, uint8_t *) {
    RbkHomeArgs h;
    rbk_unpack_home_args(a, &h);
    uint8_t mask = h.mask;
    if (!mask || (mask & ~0x0F)) return RBK_ERR_RANGE;
    uint8_t e = can_move();
    if (e) return e;
    if (motion_busy()) return RBK_ERR_BUSY;
    homing_start(mask);
    return 0;
}

static uint8_t c_move(const uint8_t *a, uint8_t *o, uint8_t *n) {
    uint8_t e = can_move();
    if (e) return e;
    if (homed_mask != 0x0F) return RBK_ERR_NOT_HOMED;
    RbkMoveArgs m;
    rbk_unpack_move_args(a, &m);
    for (uint8_t i = 0; i < RBK_AXES; i++)
        /* the planner's target - position must stay an int32 */
        if (m.pos[i] > RBK_MOVE_TARGET_MAX || m.pos[i] < -RBK_MOVE_TARGET_MAX) return RBK_ERR_RANGE;
    e = motion_move(m.pos, m.duration_ms, o);
    if (!e) *n = 1;
    return e;
}

static uint8_t c_stop(const uint8_t *, uint8_t *, uint8_t *) {
    if (homing_active()) {
        homing_abort();
        motion_resync();
    }
    planner.stop();
    return 0;
}

static uint8_t c_estop(const uint8_t *, uint8_t *, uint8_t *) {
    stepper_halt_now(RBK_ALARM_ESTOP_CMD, 1);
    return 0;
}

static uint8_t c_enable(const uint8_t *, uint8_t *, uint8_t *) {
    if (safety_alarm() || stepper_halt || stepper_abort_pin()) return RBK_ERR_ALARM;
    stepper_enable(1);
    return 0;
}

static uint8_t c_disable(const uint8_t *, uint8_t *, uint8_t *) {
    homing_abort();
    stepper_enable(0);
    motion_resync();
    homed_mask = 0;   /* unpowered joints can be moved by hand or gravity */
    return 0;
}

static uint8_t c_reset_alarm(const uint8_t *, uint8_t *, uint8_t *) { return safety_reset(); }

static uint8_t c_set_config(const uint8_t *a, uint8_t *, uint8_t *) {
    RbkSetConfigArgs c;
    rbk_unpack_set_config_args(a, &c);
    uint8_t e = config_check(c.param, c.axis, c.value);
    if (e) return e;
    if (homing_active() || motion_busy() || config_saving()) return RBK_ERR_BUSY;
    /* a reversed motor runs the counted position the wrong way: that joint is unhomed */
    if (c.param == RBK_CFG_DIR_INVERT && cfg[c.param][c.axis] != c.value)
        homed_mask &= (uint8_t)~(1 << c.axis);
    cfg[c.param][c.axis] = c.value;
    motion_config_changed();
    return 0;
}

static uint8_t c_get_config(const uint8_t *a, uint8_t *o, uint8_t *n) {
    RbkGetConfigArgs c;
    rbk_unpack_get_config_args(a, &c);
    if (c.param == 0 || c.param >= RBK_CFG_COUNT || c.axis >= RBK_AXES) return RBK_ERR_RANGE;
    RbkGetConfigReply r = {cfg[c.param][c.axis]};
    *n = rbk_pack_get_config_reply(o, &r);
    return 0;
}

static uint8_t c_save_config(const uint8_t *, uint8_t *, uint8_t *) {
    if (homing_active() || motion_busy() || config_saving()) return RBK_ERR_BUSY;
    config_save_start();
    return 0;
}

/* in flash (RAM is the Uno's scarcest resource): read an entry with entry() */
static const Entry table[] FLASH = {
    {RBK_CMD_PING, RBK_CMD_PING_ARGS_LEN, c_ping},
    {RBK_CMD_STATUS, RBK_CMD_STATUS_ARGS_LEN, c_status},
    {RBK_CMD_HOME, RBK_CMD_HOME_ARGS_LEN, c_home},
    {RBK_CMD_MOVE, RBK_CMD_MOVE_ARGS_LEN, c_move},
    {RBK_CMD_STOP, RBK_CMD_STOP_ARGS_LEN, c_stop},
    {RBK_CMD_ESTOP, RBK_CMD_ESTOP_ARGS_LEN, c_estop},
    {RBK_CMD_ENABLE, RBK_CMD_ENABLE_ARGS_LEN, c_enable},
    {RBK_CMD_DISABLE, RBK_CMD_DISABLE_ARGS_LEN, c_disable},
    {RBK_CMD_RESET_ALARM, RBK_CMD_RESET_ALARM_ARGS_LEN, c_reset_alarm},
    {RBK_CMD_SET_CONFIG, RBK_CMD_SET_CONFIG_ARGS_LEN, c_set_config},
    {RBK_CMD_GET_CONFIG, RBK_CMD_GET_CONFIG_ARGS_LEN, c_get_config},
    {RBK_CMD_SAVE_CONFIG, RBK_CMD_SAVE_CONFIG_ARGS_LEN, c_save_config},
};

uint8_t command_dispatch(uint8_t cmd, const uint8_t *args, uint8_t n, uint8_t *out,
                         uint8_t *out_len) {
    *out_len = 0;
    for (uint8_t i = 0; i < sizeof(table) / sizeof(table[0]); i++) {
        Entry e;
        memcpy_P(&e, &table[i], sizeof e);
        if (e.code != cmd) continue;
        if (n != e.args_len) return RBK_ERR_ARGS;
        return e.fn(args, out, out_len);
    }
    return RBK_ERR_UNKNOWN;
}
