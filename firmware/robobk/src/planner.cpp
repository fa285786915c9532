/* planner.cpp - see planner.h. */
#include "planner.h"
#include <math.h>

static inline int32_t iabs32(int32_t x) { return x < 0 ? -x : x; }

void Planner::reset(const int32_t *now) {
    q_head = q_count = 0;
    active = 0;
    for (uint8_t i = 0; i < RBK_AXES; i++) pos[i] = now[i];
}

uint8_t Planner::push(const Move &m) {
    if (q_count >= RBK_MOVE_QUEUE) return RBK_ERR_QUEUE_FULL;
    queue[(uint8_t)(q_head + q_count) % RBK_MOVE_QUEUE] = m;
    q_count++;
    return 0;
}

void Planner::stop() {
    q_count = 0;
    if (active) ramp.stop_at(t);
}

void Planner::begin(const Move &m, const AxisLimits &lim) {
    int32_t L = 0;
    for (uint8_t i = 0; i < RBK_AXES; i++) {
        start[i] = pos[i];
        delta[i] = m.target[i] - pos[i];
        emitted[i] = 0;
        if (iabs32(delta[i]) > L) L = iabs32(delta[i]);
    }
    /* the path speed that keeps every joint within its own limits */
    float vmax = (float)RBK_STEP_TICK_HZ, amax = 1e9f;
    for (uint8_t i = 0; i < RBK_AXES; i++) {
        if (!delta[i]) continue;
        float k = (float)L / (float)iabs32(delta[i]);
        if (lim.vmax[i] * k < vmax) vmax = lim.vmax[i] * k;
        if (lim.amax[i] * k < amax) amax = lim.amax[i] * k;
    }
    ramp.plan((float)L, vmax, amax, m.duration_ms * 0.001f);
    id = m.id;
    t = 0.0f;
    active = 1;
}

uint8_t Planner::fill(SegRing &ring, const AxisLimits &lim) {
    if (ring.full()) return 0;
    if (!active) {
        if (!q_count) return 0;
        Move m = queue[q_head];
        q_head = (uint8_t)((q_head + 1) % RBK_MOVE_QUEUE);
        q_count--;
        begin(m, lim);
    }
    const float dt = (float)RBK_SEGMENT_TICKS / (float)RBK_STEP_TICK_HZ;
    float t_end = ramp.end_time();
    float t1 = t + dt;
    uint8_t ticks = RBK_SEGMENT_TICKS;
    if (t1 >= t_end && t < t_end) {
        /* the last (possibly short) segment: land exactly on the end position */
        float rest = (t_end - t) * (float)RBK_STEP_TICK_HZ;
        int32_t need = (int32_t)ceilf(rest);
        if (need < 1) need = 1;
        if (need < RBK_SEGMENT_TICKS) ticks = (uint8_t)need;
        t1 = t_end;
    } else if (t1 >= t_end) {
        t1 = t_end;   /* past the end and still catching up: full segments */
    }
    float f = ramp.L > 0.0f ? ramp.pos(t1) / ramp.L : 1.0f;
    uint8_t at_end = t1 >= t_end;
    Segment &sg = ring.next_free();
    sg.dir = 0;
    uint8_t done = 1;
    for (uint8_t i = 0; i < RBK_AXES; i++) {
        int32_t goal;
        if (at_end && !ramp.stopping) goal = delta[i];
        else goal = (int32_t)lroundf((float)delta[i] * f);
        int32_t n = goal - emitted[i];
        if (delta[i] < 0) { n = -n; sg.dir |= (uint8_t)(1 << i); }
        if (n < 0) n = 0;                       /* never reverse inside a move */
        if (n > ticks) { n = ticks; done = 0; }  /* lagging behind: catch up next segment */
        sg.steps[i] = (uint8_t)n;
        int32_t signed_n = delta[i] < 0 ? -n : n;
        emitted[i] += signed_n;
        pos[i] += signed_n;
        if (at_end && emitted[i] != goal) done = 0;
    }
    sg.ticks = ticks;
    sg.id = id;
    sg.flags = 0;
    t = t1;
    if (at_end && done) {
        sg.flags = SEG_END;
        active = 0;
    }
    ring.commit();
    return 1;
}
