// A hand sample as the application's XrHandJointLocationsEXT: placed in its space, flags told true.
#pragma once

#include <cstdint>

#include <openxr/openxr.h>

#include "clients/openxr/hand_ring.hpp"
#include "clients/openxr/layer_config.hpp"

namespace handd::openxr {

// What the layer knows of the base space at the time asked for: the runtime's xrLocateSpace
// of the stage (the layer's reference space) in the application's baseSpace.
struct BaseFromStage {
    XrPosef pose{{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}};
    XrSpaceLocationFlags flags = 0;
};

// How the hand is, from the sample and the time asked for (the rules of docs/openxr.md).
struct HandHealth {
    bool active = false;
    bool wrist_tracked = false;   // the tracker's sample is fresh
    bool fingers_tracked = false; // and the glove's too
};
HandHealth handHealth(const HandSample& sample, Pick pick, std::int64_t t_ns,
                      const LayerConfig& config);

// Fills `out` (isActive, jointCount XR_HAND_JOINT_COUNT_EXT locations; velocities when
// `velocities` is not null: none valid) from `sample` placed by `config`'s world_from_stage
// and `base`. An inactive hand has every flag cleared and identity poses.
void writeJointLocations(const HandSample& sample, const HandHealth& health,
                         const BaseFromStage& base, const LayerConfig& config,
                         XrHandJointLocationsEXT& out, XrHandJointVelocitiesEXT* velocities);

} // namespace handd::openxr
