// A hand sample as the application's XrHandJointLocationsEXT: placed in its space, flags told true.
#include "clients/openxr/joint_locations.hpp"

#include <algorithm>
#include <cstdlib>

namespace handd::openxr {
namespace {

constexpr XrSpaceLocationFlags kValid =
    XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
constexpr XrSpaceLocationFlags kTracked =
    XR_SPACE_LOCATION_POSITION_TRACKED_BIT | XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;

struct Rigid {
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 translation{0.0};
    glm::dvec3 apply(const glm::dvec3& p) const { return rotation * p + translation; }
};

Rigid compose(const Rigid& a_from_b, const Rigid& b_from_c) {
    return {a_from_b.rotation * b_from_c.rotation, a_from_b.apply(b_from_c.translation)};
}

Rigid inverse(const Rigid& a_from_b) {
    const glm::dquat r = glm::inverse(a_from_b.rotation);
    return {r, -(r * a_from_b.translation)};
}

Rigid fromXr(const XrPosef& pose) {
    return {
        glm::dquat(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z),
        glm::dvec3(pose.position.x, pose.position.y, pose.position.z)};
}

bool isFingerJoint(int joint) {
    return joint != XR_HAND_JOINT_PALM_EXT && joint != XR_HAND_JOINT_WRIST_EXT;
}

} // namespace

std::int64_t trackedWithinNs(const HandSample& sample) {
    return std::max(kTrackedWithinMinNs, kTrackedWithinPeriods * sample.frame_period_ns);
}

HandHealth handHealth(const HandSample& sample, Pick pick, std::int64_t t_ns, std::int64_t now_ns,
                      const LayerConfig& config) {
    HandHealth health;
    if (pick == Pick::None || !sample.tracker_valid)
        return health;
    const std::int64_t distance = std::llabs(t_ns - sample.tick_ns);
    if (distance > config.max_frame_age_ns)
        return health;
    if (sample.tracker_stale && sample.tracker_age_ns > config.tracker_lost_after_ns)
        return health;
    health.active = true;
    // A frame too far from the time stands for the hand then no more than a stale sample
    // does for its device: the frame's own fresh flags are not enough.
    // A time after the newest frame (extrapolated) by that frame's age now; a time among the
    // frames kept, asked for however late, by its distance from the nearest.
    const bool fresh =
        pick != Pick::Extrapolated
            ? distance <= trackedWithinNs(sample)
            : std::max<std::int64_t>(0, now_ns - sample.tick_ns) <= trackedWithinNs(sample) &&
                  t_ns - std::max(now_ns, sample.tick_ns) <= kMaxPredictionNs;
    health.wrist_tracked = !sample.tracker_stale && fresh;
    health.fingers_tracked = health.wrist_tracked && sample.glove_valid && !sample.glove_stale;
    return health;
}

void writeJointLocations(const HandSample& sample, const HandHealth& health,
                         const BaseFromStage& base, const LayerConfig& config,
                         XrHandJointLocationsEXT& out, XrHandJointVelocitiesEXT* velocities) {
    const bool base_valid = (base.flags & kValid) == kValid;
    const bool base_tracked = (base.flags & kTracked) == kTracked;
    out.isActive = health.active && base_valid ? XR_TRUE : XR_FALSE;
    const Rigid world_from_stage{config.world_from_stage_rotation, config.stage_position_in_world};
    const Rigid base_from_world = compose(fromXr(base.pose), inverse(world_from_stage));
    for (int j = 0; j < kJoints; ++j) {
        XrHandJointLocationEXT& o = out.jointLocations[j];
        if (!out.isActive) {
            o = {0, {{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}}, 0.0f};
            continue;
        }
        const JointPose& joint = sample.joints[static_cast<std::size_t>(j)];
        const Rigid base_from_joint =
            compose(base_from_world, Rigid{joint.orientation, joint.position});
        const glm::dquat q = glm::normalize(base_from_joint.rotation);
        o.pose.orientation = {static_cast<float>(q.x), static_cast<float>(q.y),
                              static_cast<float>(q.z), static_cast<float>(q.w)};
        o.pose.position = {static_cast<float>(base_from_joint.translation.x),
                           static_cast<float>(base_from_joint.translation.y),
                           static_cast<float>(base_from_joint.translation.z)};
        o.radius = static_cast<float>(joint.radius);
        const bool tracked =
            base_tracked && (isFingerJoint(j) ? health.fingers_tracked : health.wrist_tracked);
        o.locationFlags = kValid | (tracked ? kTracked : 0);
    }
    if (velocities != nullptr) {
        for (std::uint32_t j = 0; j < velocities->jointCount; ++j)
            velocities->jointVelocities[j] = {0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
    }
}

} // namespace handd::openxr
