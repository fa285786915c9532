/* planner.h - the move queue and the segment generator (portable).
 *
 * MOVE commands queue absolute joint targets.  fill() turns the head move into fixed-length
 * segments (RBK_SEGMENT_TICKS ticks) for the step ISR: joint i's cumulative steps at the end
 * of each segment are round(delta_i * s(t)/L), so every joint arrives with exactly delta_i
 * steps and all joints stay in proportion.  Moves start and end at rest.
 */
#ifndef ROBOBK_PLANNER_H
#define ROBOBK_PLANNER_H

#include <stdint.h>
#include "protocol_gen.h"
#include "ramp.h"
#include "segment.h"

struct Move {
    int32_t target[RBK_AXES];
    uint16_t duration_ms;
    uint8_t id;
};

struct AxisLimits {
    float vmax[RBK_AXES];   /* steps/s */
    float amax[RBK_AXES];   /* steps/s^2 */
};

struct Planner {
    Move queue[RBK_MOVE_QUEUE];
    uint8_t q_head, q_count;
    /* the move being cut into segments */
    uint8_t active;
    uint8_t id;
    int32_t start[RBK_AXES], delta[RBK_AXES], emitted[RBK_AXES];
    Ramp ramp;
    float t;                 /* time of the end of the last emitted segment */
    int32_t pos[RBK_AXES];   /* position after every emitted segment */

    void reset(const int32_t *now);
    /* 0 on success, RBK_ERR_QUEUE_FULL when full. */
    uint8_t push(const Move &m);
    /* Decelerate the active move to rest and drop the queued ones. */
    void stop();
    /* Emit at most one segment into ring; returns 1 if one was emitted. */
    uint8_t fill(SegRing &ring, const AxisLimits &lim);
    uint8_t depth() const { return (uint8_t)(q_count + (active ? 1 : 0)); }
    uint8_t idle() const { return !active && q_count == 0; }

  private:
    void begin(const Move &m, const AxisLimits &lim);
};

#endif
