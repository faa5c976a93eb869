// The OpenXR joints against XR_EXT_hand_tracking's conventions: Z along bones, the palm.
// links: handd_messages
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "messages/openxr_joints.hpp"
#include "model/motion.hpp"

namespace handd::model {
namespace {

// XrHandJointEXT: 0 palm, 1 wrist, then per finger its joints from the metacarpal to the tip.
constexpr int kPalm = 0, kMiddleMetacarpal = 11, kMiddleProximal = 12;
constexpr std::array<int, 5> kFirst = {2, 6, 11, 16, 21}; // each finger's metacarpal joint
constexpr std::array<int, 5> kLast = {5, 10, 15, 20, 25}; // its tip

std::array<messages::XrJoint, messages::kOpenXrJoints> jointsOf(Side side) {
    const HandGeometry hand = HandGeometry::defaults(false, side);
    JointAngles a{};
    for (int j = 0; j < kJoints; ++j)
        a[static_cast<std::size_t>(j)] = 0.07 * (j % 5) - 0.12; // abduction and flexion both
    HandPose pose;
    const Pose world_from_wrist{Vec3(0.1, 1.2, -0.3),
                                glm::angleAxis(0.8, glm::normalize(Vec3(0.3, 1.0, -0.5)))};
    forwardKinematics(hand, world_from_wrist, clampToLimits(hand, a), pose);
    std::array<messages::XrJoint, messages::kOpenXrJoints> out;
    messages::openXrJoints(hand, pose, out);
    return out;
}

class OpenXrJoints : public ::testing::TestWithParam<Side> {};

// "The backward (+Z) direction is parallel to the corresponding bone and points away from the
// finger tip": every joint to the next of its finger, the long metacarpals included (they
// had the wrist's axes, up to 21 degrees off their bone).
TEST_P(OpenXrJoints, EachJointsZIsAlongItsBoneAwayFromTheTip) {
    const auto joints = jointsOf(GetParam());
    const auto& wrist = joints[1].world_from_joint;
    for (std::size_t f = 0; f < kFirst.size(); ++f) {
        for (int j = kFirst[f]; j < kLast[f]; ++j) {
            const Pose& here = joints[static_cast<std::size_t>(j)].world_from_joint;
            const Vec3 bone =
                joints[static_cast<std::size_t>(j + 1)].world_from_joint.position - here.position;
            EXPECT_GT(glm::dot(here.rotate(Vec3(0, 0, 1)), -glm::normalize(bone)), 1.0 - 1e-9)
                << "joint " << j;
            // +Y on the back of the hand, and a proper rotation (X = Y x Z).
            EXPECT_GT(glm::dot(here.rotate(Vec3(0, 1, 0)), wrist.rotate(Vec3(0, 1, 0))), 0.5)
                << "joint " << j;
            EXPECT_LT(
                glm::length(here.rotate(Vec3(1, 0, 0)) -
                            glm::cross(here.rotate(Vec3(0, 1, 0)), here.rotate(Vec3(0, 0, 1)))),
                1e-12)
                << "joint " << j;
        }
    }
}

// "The palm joint is located at the center of the middle finger's metacarpal bone", its +Z
// parallel to that bone, away from the finger tips.
TEST_P(OpenXrJoints, ThePalmIsAtTheCentreOfTheMiddleMetacarpalAlongIt) {
    const auto joints = jointsOf(GetParam());
    const Vec3 a = joints[kMiddleMetacarpal].world_from_joint.position;
    const Vec3 b = joints[kMiddleProximal].world_from_joint.position;
    const Pose& palm = joints[kPalm].world_from_joint;
    EXPECT_LT(glm::length(palm.position - (a + b) * 0.5), 1e-12);
    EXPECT_GT(glm::dot(palm.rotate(Vec3(0, 0, 1)), glm::normalize(a - b)), 1.0 - 1e-9);
    EXPECT_LT(glm::length(palm.rotate(Vec3(0, 1, 0)) -
                          joints[kMiddleMetacarpal].world_from_joint.rotate(Vec3(0, 1, 0))),
              1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothHands, OpenXrJoints, ::testing::Values(Side::Right, Side::Left),
                         [](const auto& param_info) {
                             return std::string(param_info.param == Side::Right ? "Right" : "Left");
                         });

} // namespace
} // namespace handd::model
