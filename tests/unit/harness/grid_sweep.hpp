// A hand sweeping over an object grid, fingers curling and opening: the large-scene tests' input.
#pragma once

#include <cmath>

#include "model/model.hpp"

namespace handd::testing {

// Objects come into reach, are pushed and grasped, and leave it again.
inline model::TickInput gridSweep(int tick) {
    const double t = tick * 1e-3;
    model::TickInput input;
    input.time_s = t;
    input.world_from_tracker.position = model::Vec3(0.25 * t, 0.05 * std::sin(3.0 * t), 0.002 * t);
    input.world_from_tracker.orientation =
        glm::angleAxis(0.3 * std::sin(2.0 * t), model::Vec3(0, 0, 1));
    for (int f = 0; f < model::kFingers; ++f) {
        for (int k = 0; k < 3; ++k) {
            input.measured[model::jointIndex(f, model::kFlex0 + k)] =
                0.6 * (1.0 - std::cos(4.0 * t + f));
        }
    }
    return input;
}

} // namespace handd::testing
