// A sensor's path memory: the motion over tau at any sample rate, stillness, stalls, the ring.
// links:
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "model/path.hpp"

namespace handd::model {
namespace {

constexpr double kTau = 0.05;

// A sensor moving at `speed` along x, sampled at `sample_hz`, seen by a loop at `tick_hz` that
// holds each sample: the motion over tau at time `until`.
Vec3 motionAt(SensorPaths& paths, double speed, double sample_hz, double tick_hz, double until) {
    double x = 0.0;
    for (long k = 0;; ++k) {
        const double t = static_cast<double>(k) / tick_hz;
        if (t > until + 1e-12) {
            break;
        }
        const double sample = std::floor(t * sample_hz + 1e-9) / sample_hz;
        x = speed * sample;
        paths.record(0, t, Vec3(x, 0.0, 0.0));
    }
    return paths.motion(0, until, kTau);
}

TEST(SensorPaths, ConstantSpeedGivesTheSameMotionAtEverySampleRate) {
    for (double hz : {20.0, 50.0, 100.0, 150.0, 500.0}) {
        SensorPaths paths;
        // Exact but for where the 10 kHz ticks see each sample: up to 0.1 ms late.
        const Vec3 m = motionAt(paths, 0.02, hz, 10000.0, 0.5001);
        EXPECT_NEAR(m.x, 0.02 * kTau, 0.02 * 1e-4) << hz << " Hz";
    }
}

TEST(SensorPaths, HeldSamplesAddOnePointAndAStillSensorStopsMovingAfterTau) {
    SensorPaths paths;
    paths.record(0, 0.000, Vec3(0.0));
    paths.record(0, 0.010, Vec3(0.001, 0, 0));
    for (int k = 11; k < 60; ++k) {
        paths.record(0, k * 0.001, Vec3(0.001, 0, 0)); // held
    }
    // The motion ends at the latest distinct point (t = 10 ms), whatever the tick.
    EXPECT_NEAR(paths.motion(0, 0.030, kTau).x, 0.001, 1e-12);
    EXPECT_NEAR(paths.motion(0, 0.059, kTau).x, 0.001, 1e-12);
    // Still for tau since then: no motion.
    EXPECT_EQ(paths.motion(0, 0.0601, kTau), Vec3(0.0));
}

TEST(SensorPaths, AMoveAfterAStillSpellRampsInOverHalfTau) {
    SensorPaths paths;
    for (int k = 0; k <= 1000; ++k) {
        paths.record(0, k * 0.001, Vec3(0.0)); // still for a second
    }
    paths.record(0, 1.001, Vec3(0.001, 0, 0));
    // The whole millimetre counts within tau: it was not spread over the still second.
    EXPECT_NEAR(paths.motion(0, 1.001, kTau).x, 0.001, 1e-12);
}

TEST(SensorPaths, AGapInTheTicksRampsInOverTheWholeGap) {
    SensorPaths paths;
    for (int k = 0; k <= 100; ++k) {
        paths.record(0, k * 0.001, Vec3(0.0));
    }
    // The loop stalls 200 ms while the finger moves 2 mm at a steady 1 cm/s.
    paths.record(0, 0.300, Vec3(0.002, 0, 0));
    EXPECT_NEAR(paths.motion(0, 0.300, kTau).x, 0.002 * 0.05 / 0.2, 1e-12);
}

TEST(SensorPaths, TheRingWrapsAndKeepsTheLatestTau) {
    SensorPaths paths;
    // A point every tick at the fastest loop for two seconds: many times the ring's size.
    const double dt = 1.0 / kMaxTickHz;
    double t = 0.0;
    for (int k = 0; k < 40000; ++k) {
        t = k * dt;
        paths.record(3, t, Vec3(0.0, 0.01 * t, 0.0));
    }
    EXPECT_NEAR(paths.motion(3, t, kMaxTau).y, 0.01 * kMaxTau, 1e-12);
    EXPECT_NEAR(paths.motion(3, t, kTau).y, 0.01 * kTau, 1e-12);
    // Other sensors are untouched.
    EXPECT_EQ(paths.motion(2, t, kTau), Vec3(0.0));
}

// A query starts from the last one's answer: the same motion, bit for bit, as a fresh memory
// of the same points gives (whose search starts from nothing), through held samples, a gap, and
// times that fall back (a clock stepped back), where the last answer may bracket the wrong point.
TEST(SensorPaths, TheLastAnswersShortcutGivesTheSearchsAnswerBitwise) {
    std::vector<std::pair<double, Vec3>> points;
    SensorPaths warm;
    double t = 0.0;
    int compared = 0;
    for (int k = 0; k < 400; ++k) {
        t += k == 150 ? 0.02 : (k == 300 ? -0.03 : 0.001); // a gap, then the clock stepped back
        const Vec3 p(k % 7 == 3 ? points.back().second.x : 1e-4 * k, 0.0, 0.0); // some held
        points.emplace_back(t, p);
        warm.record(0, t, p);
        SensorPaths fresh;
        for (const auto& [ti, pi] : points) {
            fresh.record(0, ti, pi);
        }
        const Vec3 a = warm.motion(0, t, kTau);
        const Vec3 b = fresh.motion(0, t, kTau);
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "point " << k;
        compared += a.x != 0.0;
    }
    EXPECT_GT(compared, 300);
}

} // namespace
} // namespace handd::model
