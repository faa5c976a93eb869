// Test helper: drives the model as the daemon does, from simulated devices at their own rates.
#pragma once

#include <algorithm>
#include <array>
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
// A two-hand scenario has a glove and a tracker per hand; hand 1's sample i is taken at
// i / rate + second_hand_lag_s (two devices are never in phase).
struct DeviceRunner {
    struct Rates {
        double glove_hz = 100.0;
        double tracker_hz = 120.0;
        double tick_hz = 1000.0;
        double second_hand_lag_s = 0.0; // >= 0: hand 1 samples that much later
    };
    // One hand's devices: the latest sample of each, held.
    struct Devices {
        long glove_index = -1;
        long tracker_index = -1;
        model::JointAngles angles{};
        model::Pose tracker;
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
        model.hand_count = scenario->handCount();
        for (int h = 0; h < model.hand_count; ++h) {
            model.hands[static_cast<std::size_t>(h)] = scenario->handGeometry(h);
        }
        model.params.mode = mode;
        state = model::makeState(model, scenario->scene());
        result = model::makeResult(state);
    }

    double time() const { return static_cast<double>(ticks) / rates.tick_hz; }

    // The latest sample index of a device at time t (a small guard against k/rate rounding).
    static long latest(double t, double hz) { return static_cast<long>(std::floor(t * hz + 1e-9)); }

    // Samples hand h's devices at time t (its own lag applied) and returns its tick input.
    model::TickInput sample(int h, double t) {
        Devices& d = devices[static_cast<std::size_t>(h)];
        const double lag = h == 0 ? 0.0 : rates.second_hand_lag_s;
        const long g = std::max(latest(t - lag, rates.glove_hz), 0L); // a first sample at 0
        if (g != d.glove_index) {
            d.glove_index = g;
            std::array<double, model::kMaxChannels> raw{};
            const auto n = static_cast<std::size_t>(model::channelCount(calibration.layout));
            model::rawFromAngles(calibration,
                                 scenario->angles(static_cast<double>(g) / rates.glove_hz + lag, h),
                                 std::span<double>(raw.data(), n));
            d.angles = model::calibrate(calibration, std::span<const double>(raw.data(), n));
        }
        const long k = std::max(latest(t - lag, rates.tracker_hz), 0L);
        if (k != d.tracker_index) {
            d.tracker_index = k;
            d.tracker =
                scenario->worldFromTracker(static_cast<double>(k) / rates.tracker_hz + lag, h);
        }
        model::TickInput input;
        input.time_s = t;
        input.world_from_tracker = d.tracker;
        input.measured = d.angles;
        return input;
    }

    void tick() {
        const double t = time();
        std::array<model::TickInput, model::kMaxHands> inputs{};
        for (int h = 0; h < model.hand_count; ++h) {
            inputs[static_cast<std::size_t>(h)] = sample(h, t);
        }
        model::step(model, state,
                    std::span<const model::TickInput>(inputs.data(),
                                                      static_cast<std::size_t>(model.hand_count)),
                    result);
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
    std::array<Devices, model::kMaxHands> devices{};
};

} // namespace handd::testing
