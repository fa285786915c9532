/* segment.h - the precomputed step segments passed from the planner to the step ISR.
 *
 * Single producer (main loop) / single consumer (ISR) ring; head and tail are bytes, so
 * each side's update is atomic on the AVR.  A segment says: over `ticks` step-timer ticks,
 * emit steps[i] pulses on axis i (Bresenham-spread), in direction bit i of `dir` (1 = minus).
 */
#ifndef ROBOBK_SEGMENT_H
#define ROBOBK_SEGMENT_H

#include <stdint.h>
#include "protocol_gen.h"

#define SEG_RING 16              /* power of two */
#define SEG_END 0x01             /* last segment of move `id` */

struct Segment {
    uint8_t ticks;
    uint8_t steps[RBK_AXES];
    uint8_t dir;
    uint8_t flags;
    uint8_t id;
};

struct SegRing {
    Segment buf[SEG_RING];
    volatile uint8_t head;   /* written by the producer */
    volatile uint8_t tail;   /* written by the consumer */

    void clear() { head = tail = 0; }
    uint8_t count() const { return (uint8_t)(head - tail) & (SEG_RING - 1); }
    bool full() const { return count() == SEG_RING - 1; }
    bool empty() const { return head == tail; }
    Segment &next_free() { return buf[head]; }
    void commit() { head = (uint8_t)((head + 1) & (SEG_RING - 1)); }
    Segment &front() { return buf[tail]; }
    void pop() { tail = (uint8_t)((tail + 1) & (SEG_RING - 1)); }
};

#endif
