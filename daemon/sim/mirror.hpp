// A scenario played by the other hand: the mirror image of a right-handed one.
#pragma once

#include <memory>

#include "daemon/sim/scenario.hpp"

namespace handd::sim {

// The world mirrored in its x = 0 plane: tracker poses and objects mirrored, the same
// (anatomical) joint angles, which on a left hand give the mirror-image posture. Everything
// the model computes then comes out mirrored (docs/model-hand.md), which tests check. A
// two-hand scenario's hands swap roles: hand h of the image is the mirror of hand 1 - h, so
// hand 0 is still the right (the left hand passes the sphere to the right).
std::unique_ptr<Scenario> mirror(std::unique_ptr<Scenario> right);

} // namespace handd::sim
