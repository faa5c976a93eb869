// The tracker filter on a noisy path: jitter at rest, lag in motion; docs/drivers.md's figures.
// links:
// shards: 2
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "model/tracker_filter.hpp"
#include "tests/unit/harness/noisy_tracker_path.hpp"

using namespace handd;
namespace path = handd::testing;
using model::Pose;
using path::PathPhase;
using path::PathTimes;

namespace {

struct Figures {
    double rest_mm_raw = 0.0, rest_mm = 0.0;   // RMS position error at rest
    double rest_deg_raw = 0.0, rest_deg = 0.0; // RMS orientation error at rest
    double reach_lag_ms = 0.0, reach_turn_lag_ms = 0.0, reach_max_mm = 0.0, reach_max_deg = 0.0;
    double drift_lag_ms = 0.0, drift_max_mm = 0.0;
};

double angleDeg(const model::Quat& a, const model::Quat& b) {
    return glm::length(model::rotationVector(a * glm::conjugate(b))) * 180.0 / std::numbers::pi;
}

double mm(const Pose& a, const Pose& b) {
    return glm::length(a.position - b.position) * 1000.0;
}

// The first rest from 0.5 s on: the hand has not moved yet, so every deviation from the truth
// is jitter (the settling after a move is lag, and counted as such).
bool settledRest(double t) {
    return t >= 0.5 && t < PathTimes::kReachStart;
}

// The lag (ms): the delay d that brings the output closest to the truth d earlier, in RMS
// over the phase's samples; searched in 0.25 ms steps up to 500 ms.
double lagMs(const std::vector<path::PathSample>& samples, const std::vector<Pose>& out,
             PathPhase phase, const std::function<double(const Pose&, const Pose&)>& error) {
    double best = 0.0, best_rms = 1e300;
    for (double d = 0.0; d <= 0.5; d += 0.00025) {
        double sum = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < samples.size(); ++i)
            if (path::phaseAt(samples[i].t) == phase) {
                const double e = error(out[i], path::truthAt(samples[i].t - d));
                sum += e * e;
                ++n;
            }
        const double rms = std::sqrt(sum / n);
        if (rms < best_rms) {
            best_rms = rms;
            best = d;
        }
    }
    return best * 1000.0;
}

Figures measure(const model::OneEuroSettings& settings) {
    const auto samples = path::noisyPath();
    std::vector<Pose> out;
    model::PoseFilter filter;
    for (const auto& s : samples)
        out.push_back(filter.update(s.measured, s.stamp_ns, settings));
    Figures f;
    double raw_mm2 = 0.0, mm2 = 0.0, raw_deg2 = 0.0, deg2 = 0.0;
    int rest = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Pose truth = path::truthAt(samples[i].t);
        if (settledRest(samples[i].t)) {
            raw_mm2 += std::pow(mm(samples[i].measured, truth), 2);
            mm2 += std::pow(mm(out[i], truth), 2);
            raw_deg2 += std::pow(angleDeg(samples[i].measured.orientation, truth.orientation), 2);
            deg2 += std::pow(angleDeg(out[i].orientation, truth.orientation), 2);
            ++rest;
        }
        if (path::phaseAt(samples[i].t) == PathPhase::Reach) {
            f.reach_max_mm = std::max(f.reach_max_mm, mm(out[i], truth));
            f.reach_max_deg =
                std::max(f.reach_max_deg, angleDeg(out[i].orientation, truth.orientation));
        }
        if (path::phaseAt(samples[i].t) == PathPhase::Drift)
            f.drift_max_mm = std::max(f.drift_max_mm, mm(out[i], truth));
    }
    f.rest_mm_raw = std::sqrt(raw_mm2 / rest);
    f.rest_mm = std::sqrt(mm2 / rest);
    f.rest_deg_raw = std::sqrt(raw_deg2 / rest);
    f.rest_deg = std::sqrt(deg2 / rest);
    f.reach_lag_ms = lagMs(samples, out, PathPhase::Reach, mm);
    f.reach_turn_lag_ms = lagMs(samples, out, PathPhase::Reach, [](const Pose& a, const Pose& b) {
        return angleDeg(a.orientation, b.orientation);
    });
    f.drift_lag_ms = lagMs(samples, out, PathPhase::Drift, mm);
    return f;
}

const model::Params kDefaults;
const model::OneEuroSettings kDefaultSettings = model::oneEuroSettings(kDefaults);

} // namespace

// docs/drivers.md, "The tracker filter", quotes these lines: run this test binary to see them.
TEST(TrackerFilterPath, PrintsTheFiguresOfTheDocs) {
    std::printf("synthetic path (tests/unit/harness/noisy_tracker_path.hpp): 120 Hz, noise "
                "1 mm and 0.25 deg RMS per axis\n");
    std::printf("%-34s %14s %14s %9s %9s %9s %9s %9s\n", "min_cutoff beta d_cutoff", "rest mm",
                "rest deg", "reach ms", "turn ms", "reach mm", "drift ms", "drift mm");
    const model::OneEuroSettings rows[] = {
        kDefaultSettings, {0.5, 0.0, 1.0}, {0.5, 10.0, 1.0}, {0.5, 30.0, 1.0}, {1.0, 20.0, 1.0}};
    for (const auto& s : rows) {
        const Figures f = measure(s);
        char name[64];
        std::snprintf(name, sizeof name, "%g %g %g%s", s.min_cutoff, s.beta, s.d_cutoff,
                      &s == &rows[0] ? " (defaults)" : "");
        char rest_mm[32], rest_deg[32];
        std::snprintf(rest_mm, sizeof rest_mm, "%.2f/%.2f", f.rest_mm_raw, f.rest_mm);
        std::snprintf(rest_deg, sizeof rest_deg, "%.3f/%.3f", f.rest_deg_raw, f.rest_deg);
        std::printf("%-34s %14s %14s %9.1f %9.1f %9.1f %9.1f %9.1f\n", name, rest_mm, rest_deg,
                    f.reach_lag_ms, f.reach_turn_lag_ms, f.reach_max_mm, f.drift_lag_ms,
                    f.drift_max_mm);
    }
    SUCCEED();
}

// At the defaults: a still hand's jitter falls at least fivefold (position and orientation);
// in the reach (0.94 m/s at its peak) the filter trails the hand by at most 10 ms (15 ms in
// the turn) and 10 mm; in the slow drift by at most 40 ms, which at 5 cm/s is 4 mm.
TEST(TrackerFilterPath, AtTheDefaultsJitterAtRestFallsAndLagInMotionIsBounded) {
    const Figures f = measure(kDefaultSettings);
    EXPECT_NEAR(f.rest_mm_raw, std::sqrt(3.0), 0.1) << "the path's noise is what it says";
    EXPECT_NEAR(f.rest_deg_raw, 0.25 * std::sqrt(3.0), 0.02);
    EXPECT_GE(f.rest_mm_raw / f.rest_mm, 5.0);
    EXPECT_GE(f.rest_deg_raw / f.rest_deg, 5.0);
    EXPECT_LE(f.reach_lag_ms, 10.0);
    EXPECT_LE(f.reach_turn_lag_ms, 15.0);
    EXPECT_LE(f.reach_max_mm, 10.0);
    EXPECT_LE(f.drift_lag_ms, 40.0);
    EXPECT_LE(f.drift_max_mm, 4.0);
}

// What beta buys: without it the same min_cutoff lags the reach many times longer.
TEST(TrackerFilterPath, BetaCutsTheLagAPlainLowPassWouldHave) {
    model::OneEuroSettings plain = kDefaultSettings;
    plain.beta = 0.0;
    const Figures with_beta = measure(kDefaultSettings);
    const Figures without = measure(plain);
    EXPECT_GT(without.reach_lag_ms, 3.0 * with_beta.reach_lag_ms);
    EXPECT_GT(without.reach_max_mm, 3.0 * with_beta.reach_max_mm);
}
