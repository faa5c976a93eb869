// The corrected hand as the 26 OpenXR hand joints (XR_HAND_JOINT_PALM..LITTLE_TIP).
#pragma once

#include <array>

#include "model/hand.hpp"

namespace handd::messages {

inline constexpr int kOpenXrJoints = 26;

struct XrJoint {
    model::Pose world_from_joint; // OpenXR axes: -Z distal along the bone, +Y dorsal
    double radius = 0.0;
};

// Maps the model's bone frames (y distal, z palmar) to OpenXR joint frames. The long
// fingers' metacarpal joints, which the model does not have, are placed between wrist and
// knuckles, -Z along their metacarpal; the palm at the centre of the middle metacarpal.
void openXrJoints(const model::HandGeometry& hand, const model::HandPose& pose,
                  std::array<XrJoint, kOpenXrJoints>& out);

} // namespace handd::messages
