// Planner and ramp maths: exact step counts, synchronisation, limits, STOP.
#include <doctest/doctest.h>
#include <cmath>
#include <cstdlib>
#include <random>
#include "planner.h"

struct Run {
    long steps[RBK_AXES] = {0, 0, 0, 0};
    long ticks = 0;
    int ends = 0;
    int max_seg_steps_over = 0;   // segments where steps > ticks
    long max_v_tick[RBK_AXES] = {0, 0, 0, 0};
};

static AxisLimits limits(float v, float a) {
    AxisLimits l;
    for (int i = 0; i < RBK_AXES; i++) { l.vmax[i] = v; l.amax[i] = a; }
    return l;
}

static void drain(Planner &p, SegRing &ring, const AxisLimits &lim, Run &r, int max_segments = 200000,
                  void (*hook)(Planner &, long) = nullptr) {
    for (int k = 0; k < max_segments && !(p.idle() && ring.empty()); k++) {
        p.fill(ring, lim);
        while (!ring.empty()) {
            Segment s = ring.front();
            ring.pop();
            for (int i = 0; i < RBK_AXES; i++) {
                long n = s.steps[i];
                if (n > s.ticks) r.max_seg_steps_over++;
                r.steps[i] += (s.dir & (1 << i)) ? -n : n;
            }
            r.ticks += s.ticks;
            if (s.flags & SEG_END) r.ends++;
            if (hook) hook(p, r.ticks);
        }
    }
}

TEST_CASE("a move arrives with exactly the commanded steps on every axis") {
    std::mt19937 rng(4);
    for (int trial = 0; trial < 300; trial++) {
        Planner p;
        int32_t zero[RBK_AXES] = {0, 0, 0, 0};
        int32_t start[RBK_AXES];
        for (int i = 0; i < RBK_AXES; i++) start[i] = (int32_t)(rng() % 2001) - 1000;
        p.reset(trial % 2 ? start : zero);
        Move m;
        for (int i = 0; i < RBK_AXES; i++) m.target[i] = (int32_t)(rng() % 8001) - 4000;
        m.duration_ms = (uint16_t)(trial % 3 ? 0 : rng() % 4000);
        m.id = (uint8_t)trial;
        REQUIRE(p.push(m) == 0);
        SegRing ring;
        ring.clear();
        Run r;
        float v = 200.0f + (float)(rng() % 5000), a = 500.0f + (float)(rng() % 20000);
        drain(p, ring, limits(v, a), r);
        const int32_t *s0 = trial % 2 ? start : zero;
        for (int i = 0; i < RBK_AXES; i++) CHECK(r.steps[i] == m.target[i] - s0[i]);
        CHECK(r.ends == 1);
        CHECK(r.max_seg_steps_over == 0);
        CHECK(p.idle());
        for (int i = 0; i < RBK_AXES; i++) CHECK(p.pos[i] == m.target[i]);
    }
}

TEST_CASE("joints stay in proportion: the cumulative steps follow delta_i * s/L") {
    Planner p;
    int32_t z[RBK_AXES] = {0, 0, 0, 0};
    p.reset(z);
    Move m = {{3000, -1500, 750, 10}, 0, 1};
    p.push(m);
    SegRing ring;
    ring.clear();
    AxisLimits lim = limits(2000, 4000);
    long acc[RBK_AXES] = {0, 0, 0, 0};
    while (!(p.idle() && ring.empty())) {
        p.fill(ring, lim);
        while (!ring.empty()) {
            Segment s = ring.front();
            ring.pop();
            for (int i = 0; i < RBK_AXES; i++) acc[i] += (s.dir & (1 << i)) ? -s.steps[i] : s.steps[i];
            double f = (double)acc[0] / 3000.0;
            for (int i = 1; i < RBK_AXES; i++)
                CHECK(std::fabs(acc[i] - f * m.target[i]) <= 1.0);
        }
    }
}

TEST_CASE("speed limit and move time follow the trapezoid") {
    Planner p;
    int32_t z[RBK_AXES] = {0, 0, 0, 0};
    p.reset(z);
    Move m = {{4000, 0, 0, 0}, 0, 1};
    p.push(m);
    SegRing ring;
    ring.clear();
    Run r;
    drain(p, ring, limits(800, 1000), r);
    double T = 4000.0 / 800 + 800.0 / 1000;   // cruise + one ramp
    double t = (double)r.ticks / RBK_STEP_TICK_HZ;
    CHECK(t == doctest::Approx(T).epsilon(0.01));
}

TEST_CASE("the slowest joint limits the path speed") {
    Planner p;
    int32_t z[RBK_AXES] = {0, 0, 0, 0};
    p.reset(z);
    Move m = {{1000, 1000, 0, 0}, 0, 1};
    p.push(m);
    SegRing ring;
    ring.clear();
    AxisLimits lim = limits(5000, 1e6f);
    lim.vmax[1] = 500;   // joint 2 is slow: the move takes 2 s
    Run r;
    drain(p, ring, lim, r);
    CHECK((double)r.ticks / RBK_STEP_TICK_HZ == doctest::Approx(2.0).epsilon(0.02));
}

TEST_CASE("a requested duration slows a move but never breaks the limits") {
    for (int ms : {500, 1500, 3000}) {
        Planner p;
        int32_t z[RBK_AXES] = {0, 0, 0, 0};
        p.reset(z);
        Move m = {{400, 0, 0, 0}, (uint16_t)ms, 1};
        p.push(m);
        SegRing ring;
        ring.clear();
        Run r;
        drain(p, ring, limits(800, 1000), r);
        double fastest = 2.0 * std::sqrt(400.0 / 1000.0);   // triangle at a = 1000
        double want = ms / 1000.0 > fastest ? ms / 1000.0 : fastest;
        CHECK((double)r.ticks / RBK_STEP_TICK_HZ == doctest::Approx(want).epsilon(0.02));
        CHECK(r.steps[0] == 400);
    }
}

TEST_CASE("moves queue up to the queue size, then QUEUE_FULL") {
    Planner p;
    int32_t z[RBK_AXES] = {0, 0, 0, 0};
    p.reset(z);
    Move m = {{10, 0, 0, 0}, 0, 0};
    for (int i = 0; i < RBK_MOVE_QUEUE; i++) CHECK(p.push(m) == 0);
    CHECK(p.push(m) == RBK_ERR_QUEUE_FULL);
    CHECK(p.depth() == RBK_MOVE_QUEUE);
}

TEST_CASE("a zero-length move still completes") {
    Planner p;
    int32_t z[RBK_AXES] = {5, 5, 5, 5};
    p.reset(z);
    Move m = {{5, 5, 5, 5}, 0, 3};
    p.push(m);
    SegRing ring;
    ring.clear();
    Run r;
    drain(p, ring, limits(800, 1000), r);
    CHECK(r.ends == 1);
    CHECK(r.steps[0] == 0);
}

static long stop_at_ticks;
static void stop_hook(Planner &p, long ticks) {
    if (ticks >= stop_at_ticks && ticks < stop_at_ticks + RBK_SEGMENT_TICKS) p.stop();
}

TEST_CASE("STOP decelerates to rest within v^2/2a and drops the queue") {
    Planner p;
    int32_t z[RBK_AXES] = {0, 0, 0, 0};
    p.reset(z);
    Move m = {{20000, 10000, 0, 0}, 0, 1};
    Move m2 = {{0, 0, 0, 0}, 0, 2};
    p.push(m);
    p.push(m2);
    SegRing ring;
    ring.clear();
    Run r;
    stop_at_ticks = RBK_STEP_TICK_HZ * 3;   // stop at t = 3 s, cruising at 800
    drain(p, ring, limits(800, 1000), r, 200000, stop_hook);
    // at 3 s: 0.8 s of ramp (320 steps) + 2.2 s at 800 = 2080; decel adds 320
    CHECK(r.steps[0] == doctest::Approx(2400).epsilon(0.02));
    CHECK(std::labs(2 * r.steps[1] - r.steps[0]) <= 2);
    CHECK(r.ends == 1);
    CHECK(p.idle());
    CHECK(p.pos[0] == r.steps[0]);
}

TEST_CASE("ramp: position is monotone and continuous") {
    Ramp rp;
    rp.plan(1000, 800, 1000, 0);
    float prev = 0;
    for (float t = 0; t <= rp.T + 0.01f; t += 0.001f) {
        float s = rp.pos(t);
        CHECK(s >= prev - 1e-3f);
        CHECK(s - prev <= 800 * 0.001f + 1e-2f);
        prev = s;
    }
    CHECK(rp.pos(rp.T) == doctest::Approx(1000));
}
