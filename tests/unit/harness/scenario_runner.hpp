// Test helper: drives the model from a scripted scenario at a fixed tick rate.
#pragma once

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
        model.hands[0] = scenario->hand();
        model.params.mode = mode;
        state = model::makeState(model, scenario->scene());
        result = model::makeResult(state);
    }

    double time() const { return static_cast<double>(ticks) / rate; }

    void tick() {
        model::TickInput input;
        input.time_s = time();
        input.world_from_tracker = scenario->worldFromTracker(input.time_s);
        input.measured = scenario->angles(input.time_s);
        model::step(model, state, input, result);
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
