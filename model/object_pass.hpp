// The step's per-object passes, after the sensors' work: grasps, the report, the grid's follow.
#pragma once

#include "model/model.hpp"

namespace handd::model {

// Grasp: each hand's automaton of each object that may change (§7), the holder's first, so
// that a secure grasp belongs to one hand at a time (docs/model.md, "Two hands").
void updateGrasps(const Model& model, State& state, double time_s, int hands,
                  const TickResult& result);

// Each object's pose and this tick's increments into the result, naming those that changed.
void reportObjects(State& state, TickResult& result);

// A secure grasp carries its object with the holder's wrist: the object and the memories of
// the sensors touching it, of either hand, take the wrist's rigid increment since last tick.
void carryGraspedObjects(State& state, int holder, const Pose& world_from_wrist);

// Does every object the step visits stand where its decisions saw it, bit for bit (the
// fingers moved none, or by a displacement that rounded away, as a slab held still)? Then the
// distances the automaton took at the measured centres hold for the posture correction.
bool objectsWhereDecided(const State& state);

// The grid follows the objects that may have moved.
void followObjects(State& state);

} // namespace handd::model
