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

// How old the frame a time is answered from may be and still be tracked: handd's own stale
// rule ("Stale samples", docs/protocol.md) applied to the frames, four frame periods, at least
// 20 ms. A time among the frames kept is measured from the nearest, however late it is asked
// for; a time after the newest (the display time an application predicts, some tens of ms
// ahead) by the newest frame's age now, so that fresh frames
// stay tracked for a prediction and frames that stopped do not. Beyond that, or a prediction
// more than kMaxPredictionNs past now, the pose is the held frame's: valid until
// max_frame_age, not tracked.
inline constexpr std::int64_t kTrackedWithinMinNs = 20'000'000;
inline constexpr std::int64_t kTrackedWithinPeriods = 4;
inline constexpr std::int64_t kMaxPredictionNs = 100'000'000;
std::int64_t trackedWithinNs(const HandSample& sample);

// How the hand is, from the sample and the time asked for (the rules of docs/openxr.md).
struct HandHealth {
    bool active = false;
    bool wrist_tracked = false;   // the tracker's sample is fresh
    bool fingers_tracked = false; // and the glove's too
};
// `now_ns`: CLOCK_MONOTONIC when asked.
HandHealth handHealth(const HandSample& sample, Pick pick, std::int64_t t_ns, std::int64_t now_ns,
                      const LayerConfig& config);

// Fills `out` (isActive, jointCount XR_HAND_JOINT_COUNT_EXT locations; velocities when
// `velocities` is not null: none valid) from `sample` placed by `config`'s world_from_stage
// and `base`. An inactive hand has every flag cleared and identity poses.
void writeJointLocations(const HandSample& sample, const HandHealth& health,
                         const BaseFromStage& base, const LayerConfig& config,
                         XrHandJointLocationsEXT& out, XrHandJointVelocitiesEXT* velocities);

} // namespace handd::openxr
