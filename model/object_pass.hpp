// The step's per-object passes, after the sensors' work: grasps, the report, the grid's follow.
#pragma once

#include "model/model.hpp"

namespace handd::model {

// Grasp: the hand-level automaton of each object that may change (§7).
void updateGrasps(const Model& model, State& state, const TickInput& input,
                  const TickResult& result);

// Each object's pose and this tick's increments into the result, naming those that changed.
void reportObjects(State& state, TickResult& result);

// The grid follows the objects that may have moved.
void followObjects(State& state);

} // namespace handd::model
