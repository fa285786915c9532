/* command.cpp - see command.h.  One handler per command, looked up in a table. */
#include "command.h"
#include "config.h"
#include "homing.h"
#include "motion.h"
#include "protocol_gen.h"
#include "safety.h"
#include "stepper.h"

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
    o[0] = RBK_PROTOCOL_VERSION;
    put_u16(o + 1, FIRMWARE_VERSION);
    put_u16(o + 3, (uint16_t)RBK_STEP_TICK_HZ);
    *n = 5;
    return 0;
}

static uint8_t c_status(const uint8_t *, uint8_t *o, uint8_t *n) {
    int32_t p[RBK_AXES];
    stepper_positions(p);
    o[0] = state_now();
    o[1] = safety_alarm() ? safety_alarm() : stepper_halt;
    o[2] = homed_mask;
    o[3] = (uint8_t)((stepper_enabled() ? RBK_FLAG_ENABLED : 0) |
                     (stepper_abort_pin() ? RBK_FLAG_ESTOP_PIN : 0) | (stepper_limits() << 2));
    o[4] = planner.depth();
    o[5] = (uint8_t)(RBK_MOVE_QUEUE - planner.q_count);
    for (uint8_t i = 0; i < RBK_AXES; i++) put_i32(o + 6 + 4 * i, p[i]);
    *n = 22;
    return 0;
}

static uint8_t c_home(const uint8_t *a, uint8_t *, uint8_t *) {
    uint8_t mask = a[0];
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
    int32_t t[RBK_AXES];
    for (uint8_t i = 0; i < RBK_AXES; i++) {
        t[i] = get_i32(a + 4 * i);
        /* the planner's target - position must stay an int32 */
        if (t[i] > MOVE_TARGET_MAX || t[i] < -MOVE_TARGET_MAX) return RBK_ERR_RANGE;
    }
    e = motion_move(t, get_u16(a + 16), o);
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
    int32_t v = get_i32(a + 2);
    uint8_t e = config_check(a[0], a[1], v);
    if (e) return e;
    if (homing_active() || motion_busy()) return RBK_ERR_BUSY;
    /* a reversed motor runs the counted position the wrong way: that joint is unhomed */
    if (a[0] == RBK_CFG_DIR_INVERT && cfg[a[0]][a[1]] != v) homed_mask &= (uint8_t)~(1 << a[1]);
    cfg[a[0]][a[1]] = v;
    motion_config_changed();
    return 0;
}

static uint8_t c_get_config(const uint8_t *a, uint8_t *o, uint8_t *n) {
    if (a[0] == 0 || a[0] >= RBK_CFG_COUNT || a[1] >= RBK_AXES) return RBK_ERR_RANGE;
    put_i32(o, cfg[a[0]][a[1]]);
    *n = 4;
    return 0;
}

static const Entry table[] = {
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
};

uint8_t command_dispatch(uint8_t cmd, const uint8_t *args, uint8_t n, uint8_t *out,
                         uint8_t *out_len) {
    *out_len = 0;
    for (uint8_t i = 0; i < sizeof(table) / sizeof(table[0]); i++) {
        if (table[i].code != cmd) continue;
        if (n != table[i].args_len) return RBK_ERR_ARGS;
        return table[i].fn(args, out, out_len);
    }
    return RBK_ERR_UNKNOWN;
}
