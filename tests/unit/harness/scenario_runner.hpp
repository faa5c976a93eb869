// Test helper: drives the model from a scripted scenario (one hand or two) at a fixed tick rate.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "daemon/sim/scenario.hpp"
#include "model/model.hpp"

namespace handd::testing {

struct ScenarioRunner {
    explicit ScenarioRunner(std::string_view name, model::Mode mode = model::Mode::Coupled,
                            double rate_hz = 1000.0)
        : scenario(sim::makeScenario(name))
        , rate(rate_hz) {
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

    double time() const { return static_cast<double>(ticks) / rate; }

    // Every hand the model drives, hand h from the scenario's hand h.
    void tick() {
        std::array<model::TickInput, model::kMaxHands> inputs{};
        for (int h = 0; h < model.hand_count; ++h) {
            model::TickInput& input = inputs[static_cast<std::size_t>(h)];
            input.time_s = time();
            input.world_from_tracker = scenario->worldFromTracker(input.time_s, h);
            input.measured = scenario->angles(input.time_s, h);
        }
        model::step(model, state,
                    std::span<const model::TickInput>(inputs.data(),
                                                      static_cast<std::size_t>(model.hand_count)),
                    result);
        ++ticks;
    }

    void runUntil(double t) {
        while (time() < t) {
            tick();
        }
    }

    std::unique_ptr<sim::Scenario> scenario;
    double rate;
    model::Model model;
    model::State state;
    model::TickResult result;
    std::uint64_t ticks = 0;
};

} // namespace handd::testing
