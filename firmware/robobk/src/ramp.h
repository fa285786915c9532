/* ramp.h - trapezoidal velocity profiles along a move's path (portable, float).
 *
 * The path parameter s runs from 0 to L = the largest |delta| of any joint (the dominant
 * axis' steps); every joint i moves delta_i * s / L, so all joints start, cruise and stop
 * together.  Speeds and accelerations are in dominant-axis steps/s and steps/s^2.
 */
#ifndef ROBOBK_RAMP_H
#define ROBOBK_RAMP_H

#include <stdint.h>

struct Ramp {
    float L;      /* path length (steps of the dominant axis) */
    float v;      /* cruise speed */
    float a;      /* acceleration */
    float ta;     /* end of acceleration */
    float tc;     /* end of cruise */
    float T;      /* total time */
    /* decelerate-now state (STOP) */
    uint8_t stopping;
    float t0, s0, v0, T_stop, s_stop;

    /* Plan a move of length L under vmax/amax; duration > 0 asks for a move that long
     * (slower than the limits allow when it is longer; the limits win when it is shorter). */
    void plan(float L, float vmax, float amax, float duration);
    float pos(float t) const;       /* s(t), clamped to [0, L] */
    float vel(float t) const;
    float end_time() const { return stopping ? T_stop : T; }
    /* Switch to decelerating from time t at the same acceleration; the move then ends at
     * s_stop <= L. */
    void stop_at(float t);
};

#endif
