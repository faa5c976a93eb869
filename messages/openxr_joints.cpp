// The corrected hand as the 26 OpenXR hand joints.
#include "messages/openxr_joints.hpp"

#include <glm/gtc/quaternion.hpp>

namespace handd::messages {

namespace {

// Model bone frame -> OpenXR joint frame: X_xr = -x, Y_xr = -z (dorsal), Z_xr = -y, so
// -Z_xr points distal. The columns are a proper rotation (determinant +1).
const model::Quat& boneFromXr() {
    static const model::Quat q = glm::quat_cast(
        model::Mat3(model::Vec3{-1, 0, 0}, model::Vec3{0, 0, -1}, model::Vec3{0, -1, 0}));
    return q;
}

model::Pose toXr(const model::Pose& world_from_bone) {
    return model::Pose{world_from_bone.position, world_from_bone.orientation * boneFromXr()};
}

// OpenXR's frame for a joint the model has no bone frame for: at `position`, +Z parallel to
// the bone to `distal` and pointing away from it (the spec's convention for every joint), +Y
// as near the wrist's dorsal +Y as that allows, X = Y x Z (for either hand, as OpenXR's axes).
model::Pose alongBone(const model::Vec3& position, const model::Vec3& distal,
                      const model::Pose& xr_wrist) {
    const model::Vec3 z = glm::normalize(position - distal);
    const model::Vec3 dorsal = xr_wrist.rotate(model::Vec3(0, 1, 0));
    const model::Vec3 y = glm::normalize(dorsal - glm::dot(dorsal, z) * z);
    return model::Pose{position,
                       glm::normalize(glm::quat_cast(model::Mat3(glm::cross(y, z), y, z)))};
}

double sensorRadius(const model::HandGeometry& hand, int finger, int segment) {
    const int index = model::fingerSensorIndex(finger, segment);
    return index < hand.sensor_count ? hand.sensors[index].radius : 0.008;
}

} // namespace

void openXrJoints(const model::HandGeometry& hand, const model::HandPose& pose,
                  std::array<XrJoint, kOpenXrJoints>& out) {
    const model::Pose& wrist = pose.world_from_wrist;
    const model::Pose xr_wrist = toXr(wrist);
    // A long finger's metacarpal joint (the model keeps the metacarpus rigid, with no bone
    // frames for it): a fifth of the way from wrist to knuckle, along its metacarpal.
    const auto metacarpal = [&](int f) {
        const model::Vec3 knuckle = pose.bone[f][0].position;
        return alongBone(wrist.position + (knuckle - wrist.position) * 0.2, knuckle, xr_wrist);
    };

    // Palm: at the centre of the middle finger's metacarpal bone (its metacarpal joint to its
    // knuckle), its axes that bone's.
    const model::Vec3 middle_knuckle = pose.bone[model::kMiddle][0].position;
    const model::Pose middle_metacarpal = metacarpal(model::kMiddle);
    out[0] = {
        alongBone((middle_metacarpal.position + middle_knuckle) * 0.5, middle_knuckle, xr_wrist),
        0.02};
    out[1] = {xr_wrist, 0.02};

    int j = 2;
    for (int f = 0; f < model::kFingers; ++f) {
        const auto& bones = pose.bone[f];
        if (f == model::kThumb) {
            // The thumb's segment 0 is its metacarpal: four joints, no intermediate.
            for (int k = 0; k < 4; ++k)
                out[j++] = {toXr(bones[k]), sensorRadius(hand, f, k < 3 ? k : 2)};
            continue;
        }
        out[j++] = {f == model::kMiddle ? middle_metacarpal : metacarpal(f),
                    sensorRadius(hand, f, 0) * 1.2};
        for (int k = 0; k < 4; ++k)
            out[j++] = {toXr(bones[k]), sensorRadius(hand, f, k < 3 ? k : 2)};
    }
}

} // namespace handd::messages
