/* ramp.cpp - see ramp.h.  Notes: closed-form trapezoid/triangle; O(1) per query. */
#include "ramp.h"
#include <math.h>

void Ramp::plan(float L_, float vmax, float amax, float duration) {
    L = L_;
    a = amax;
    stopping = 0;
    if (L <= 0.0f) {
        v = ta = tc = T = 0.0f;
        return;
    }
    float v_peak = sqrtf(a * L);      /* triangle peak if never cruising */
    float vv = vmax < v_peak ? vmax : v_peak;
    if (duration > 0.0f) {
        /* T = L/v + v/a  ->  v^2 - a T v + a L = 0, the smaller root */
        float disc = a * a * duration * duration - 4.0f * a * L;
        if (disc >= 0.0f) {
            float want = 0.5f * (a * duration - sqrtf(disc));
            if (want < vv) vv = want;
        }
    }
    if (vv <= 0.0f) vv = 1.0f;
    v = vv;
    float t_acc = v / a;
    float d_acc = 0.5f * v * t_acc;
    if (2.0f * d_acc > L) d_acc = 0.5f * L;   /* rounding guard */
    ta = t_acc;
    tc = ta + (L - 2.0f * d_acc) / v;
    T = tc + ta;
}

float Ramp::pos(float t) const {
    float s;
    if (t <= 0.0f) return 0.0f;
    if (stopping) {
        if (t >= T_stop) return s_stop;
        float u = t - t0;
        s = s0 + v0 * u - 0.5f * a * u * u;
    } else if (t < ta) {
        s = 0.5f * a * t * t;
    } else if (t < tc) {
        s = 0.5f * a * ta * ta + v * (t - ta);
    } else if (t < T) {
        float u = T - t;
        s = L - 0.5f * a * u * u;
    } else {
        s = L;
    }
    if (s > L) s = L;
    if (s < 0.0f) s = 0.0f;
    return s;
}

float Ramp::vel(float t) const {
    if (t <= 0.0f) return 0.0f;
    if (stopping) {
        float u = t - t0;
        float w = v0 - a * u;
        return w > 0.0f ? w : 0.0f;
    }
    if (t < ta) return a * t;
    if (t < tc) return v;
    if (t < T) return a * (T - t);
    return 0.0f;
}

void Ramp::stop_at(float t) {
    if (stopping) return;
    float s = pos(t), w = vel(t);
    t0 = t;
    s0 = s;
    v0 = w;
    T_stop = t + w / a;
    s_stop = s + 0.5f * w * w / a;
    if (s_stop > L) {
        s_stop = L;
        if (T_stop > T) T_stop = T;
    }
    stopping = 1;
}
