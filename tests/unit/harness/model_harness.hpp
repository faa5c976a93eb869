// Test helper: drives the model as the daemon does, from simulated devices at their own rates.
#pragma once

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "daemon/sim/scenario.hpp"
#include "model/calibration.hpp"
#include "model/model.hpp"

namespace handd::testing {

// The daemon's path without its threads: the glove samples the scenario's angles at glove_hz
// and turns them into raw channels (rawFromAngles), the loop calibrates them back, the
// tracker samples the pose at tracker_hz, and every tick sees the latest sample of each,
// held between samples. Device sample i is taken at i / rate; tick k runs at k / tick_hz.
struct DeviceRunner {
    struct Rates {
        double glove_hz = 100.0;
        double tracker_hz = 120.0;
        double tick_hz = 1000.0;
    };

    DeviceRunner(std::string_view name, model::Mode mode, Rates r)
        : DeviceRunner(sim::makeScenario(name), mode, r) {}

    DeviceRunner(std::unique_ptr<sim::Scenario> s, model::Mode mode, Rates r)
        : scenario(std::move(s))
        , rates(r)
        , calibration(model::Calibration::defaults(model::GloveLayout::CyberGlove22)) {
        if (!scenario) {
            throw std::invalid_argument("unknown scenario");
        }
        model.hands[0] = scenario->hand();
        model.params.mode = mode;
        state = model::makeState(model, scenario->scene());
        result = model::makeResult(state);
    }

    double time() const { return static_cast<double>(ticks) / rates.tick_hz; }

    // The latest sample index of a device at time t (a small guard against k/rate rounding).
    static long latest(double t, double hz) { return static_cast<long>(std::floor(t * hz + 1e-9)); }

    void tick() {
        const double t = time();
        const long g = latest(t, rates.glove_hz);
        if (g != glove_index) {
            glove_index = g;
            std::array<double, model::kMaxChannels> raw{};
            const auto n = static_cast<std::size_t>(model::channelCount(calibration.layout));
            model::rawFromAngles(calibration,
                                 scenario->angles(static_cast<double>(g) / rates.glove_hz),
                                 std::span<double>(raw.data(), n));
            angles = model::calibrate(calibration, std::span<const double>(raw.data(), n));
        }
        const long k = latest(t, rates.tracker_hz);
        if (k != tracker_index) {
            tracker_index = k;
            tracker = scenario->worldFromTracker(static_cast<double>(k) / rates.tracker_hz);
        }
        model::TickInput input;
        input.time_s = t;
        input.world_from_tracker = tracker;
        input.measured = angles;
        model::step(model, state, input, result);
        ++ticks;
    }

    // A loop late by `seconds`: the deadlines in between are skipped, as the live source
    // does; the devices go on sampling meanwhile.
    void stall(double seconds) {
        ticks += static_cast<std::uint64_t>(std::llround(seconds * rates.tick_hz));
    }

    void runUntil(double t) {
        while (time() < t) {
            tick();
        }
    }

    std::unique_ptr<sim::Scenario> scenario;
    Rates rates;
    model::Calibration calibration;
    model::Model model;
    model::State state;
    model::TickResult result;
    std::uint64_t ticks = 0;
    long glove_index = -1;
    long tracker_index = -1;
    model::JointAngles angles{};
    model::Pose tracker;
};

} // namespace handd::testing
