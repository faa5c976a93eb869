// A sensor's path memory: the motion over tau at any sample rate, stillness, stalls, the ring.
// links:
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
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

// The path with every point ever recorded, queried by a plain scan: what a ring of all the
// room (2,002 points a sensor) answers wherever times never fall.
class FullHistory {
public:
    void record(double t, const Vec3& p) {
        const double since = points_.empty() ? t : seen_;
        seen_ = t;
        if (!points_.empty() && points_.back().p == p)
            return;
        points_.push_back(PathPoint{t, since, p});
    }
    Vec3 motion(double now, double tau) const {
        if (points_.size() < 2)
            return Vec3(0.0);
        const PathPoint& latest = points_.back();
        if (now - latest.t >= tau)
            return Vec3(0.0);
        const double s = latest.t - tau;
        const double ramp = 0.5 * tau;
        if (points_.front().t > s)
            return latest.p - points_.front().p;
        std::size_t b = points_.size() - 1; // the youngest point at or before s
        while (points_[b].t > s)
            --b;
        const PathPoint& before = points_[b];
        if (b + 1 == points_.size())
            return latest.p - before.p;
        const PathPoint& after = points_[b + 1];
        const double start = std::max(before.t, std::min(after.t - ramp, after.since));
        if (s <= start)
            return latest.p - before.p;
        return latest.p - (before.p + (after.p - before.p) * ((s - start) / (after.t - start)));
    }

private:
    std::vector<PathPoint> points_;
    double seen_ = 0.0;
};

// Rings that start small and grow only while their oldest point may still be asked for give
// the motion of the whole history bit for bit, at loop rates from 100 Hz to the fastest, with
// held samples and gaps; at 1 kHz a ring stays at 128 points, at the fastest it has all its
// room; a copy answers as the original does.
TEST(SensorPaths, GrowingRingsAnswerAsTheWholeHistoryBitwise) {
    std::mt19937 random(7);
    const double rates[] = {100.0, 500.0, 1000.0, 2000.0, 10000.0, kMaxTickHz};
    const double taus[] = {0.01, kTau, kMaxTau};
    SensorPaths paths;
    FullHistory reference;
    double t = 0.0, x = 0.0;
    int compared = 0;
    for (int segment = 0; segment < 24; ++segment) {
        const double hz = rates[random() % 6];
        const int ticks = static_cast<int>(hz * 0.15) + static_cast<int>(random() % 200);
        for (int k = 0; k < ticks; ++k) {
            t += (random() % 500 == 0) ? 0.03 : 1.0 / hz; // now and then a late loop's gap
            if (random() % 4 != 0)
                x += 1e-5 * static_cast<double>(random() % 100); // some samples held
            const Vec3 p(x, 0.5 * x, 0.0);
            paths.record(0, t, p);
            reference.record(t, p);
            const double tau = taus[random() % 3];
            const Vec3 a = paths.motion(0, t, tau), b = reference.motion(t, tau);
            ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "segment " << segment << " tick " << k;
            compared += a.x != 0.0;
        }
    }
    EXPECT_GT(compared, 1000);
    EXPECT_LE(paths.ringSize(0), static_cast<std::size_t>(std::ceil(kMaxTau * kMaxTickHz)) + 2);

    SensorPaths copy = paths;
    for (int k = 0; k < 300; ++k) {
        t += 1e-3;
        x += 1e-4;
        paths.record(0, t, Vec3(x, 0.0, 0.0));
        copy.record(0, t, Vec3(x, 0.0, 0.0));
        const Vec3 a = paths.motion(0, t, kTau), b = copy.motion(0, t, kTau);
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "copy, tick " << k;
    }

    SensorPaths at1k, fastest;
    for (int k = 0; k < 5000; ++k) {
        at1k.record(1, k * 1e-3, Vec3(k * 1e-6, 0.0, 0.0));
        fastest.record(1, k / kMaxTickHz, Vec3(k * 1e-6, 0.0, 0.0));
    }
    EXPECT_EQ(at1k.ringSize(1), 128u) << "0.1 s of 1 kHz points and the one before";
    EXPECT_EQ(fastest.ringSize(1), static_cast<std::size_t>(std::ceil(kMaxTau * kMaxTickHz)) + 2);
    EXPECT_EQ(at1k.ringSize(2), SensorPaths::kFirstRing) << "a sensor never recorded";
}

} // namespace
} // namespace handd::model
