// Left hands: the mirror image of the right one, and every scenario played by it mirrored.
// links: handd_sim handd_messages
// shards: 2
#include <gtest/gtest.h>

#include <string>

#include "messages/openxr_joints.hpp"
#include "model/motion.hpp"
#include "tests/unit/harness/model_harness.hpp"

namespace handd::model {
namespace {

using handd::testing::DeviceRunner;

// The mirror image of an axial vector (a rotation's Euler vector): -M w.
Vec3 mirroredAxial(const Vec3& w) {
    return Vec3{w.x, -w.y, -w.z};
}

double gap(const Vec3& a, const Vec3& b) {
    return glm::length(a - b);
}

TEST(LeftHand, TheDefaultLeftHandIsTheMirrorImageOfTheRight) {
    const HandGeometry right = HandGeometry::defaults();
    const HandGeometry left = HandGeometry::defaults(false, Side::Left);
    EXPECT_EQ(left.side, Side::Left);
    EXPECT_LT(left.fingers[kThumb].wrist_from_base.position.x, 0.0) << "the thumb is at -x";
    JointAngles a{};
    for (int j = 0; j < kJoints; ++j) {
        a[static_cast<std::size_t>(j)] = 0.05 * (j % 7) - 0.1; // abduction and flexion both
    }
    HandPose r, l;
    forwardKinematics(right, Pose{}, clampToLimits(right, a), r);
    forwardKinematics(left, Pose{}, clampToLimits(left, a), l);
    for (int s = 0; s < right.sensor_count; ++s) {
        EXPECT_LT(gap(l.sensor_centre[static_cast<std::size_t>(s)],
                      mirrored(r.sensor_centre[static_cast<std::size_t>(s)])),
                  1e-15)
            << "sensor " << s;
    }
    // onSide is an involution and leaves a hand already on its side alone.
    EXPECT_EQ(onSide(onSide(right, Side::Left), Side::Right).fingers[kThumb].wrist_from_base,
              right.fingers[kThumb].wrist_from_base);
    EXPECT_EQ(onSide(left, Side::Left).fingers[kIndex].wrist_from_base,
              left.fingers[kIndex].wrist_from_base);
}

// The OpenXR joints of a left hand: positions mirrored; axes as OpenXR defines them for either
// hand (+Y dorsal, -Z distal, X = Y x Z, so +X points radially on a left hand).
TEST(LeftHand, OpenXrJointsAreMirroredWithOpenXrsOwnAxes) {
    const HandGeometry right = HandGeometry::defaults();
    const HandGeometry left = HandGeometry::defaults(false, Side::Left);
    JointAngles a{};
    a[jointIndex(kIndex, kFlex0)] = 0.4;
    a[jointIndex(kIndex, kAbduction)] = -0.2;
    a[jointIndex(kThumb, kFlex0)] = 0.5;
    HandPose r, l;
    forwardKinematics(right, Pose{}, a, r);
    forwardKinematics(left, Pose{}, a, l);
    std::array<messages::XrJoint, messages::kOpenXrJoints> xr_r, xr_l;
    messages::openXrJoints(right, r, xr_r);
    messages::openXrJoints(left, l, xr_l);
    for (int j = 0; j < messages::kOpenXrJoints; ++j) {
        const Pose& pr = xr_r[static_cast<std::size_t>(j)].world_from_joint;
        const Pose& pl = xr_l[static_cast<std::size_t>(j)].world_from_joint;
        EXPECT_LT(gap(pl.position, mirrored(pr.position)), 1e-15) << "joint " << j;
        const Vec3 y = pl.rotate(Vec3(0, 1, 0)), z = pl.rotate(Vec3(0, 0, 1));
        EXPECT_LT(gap(y, mirrored(pr.rotate(Vec3(0, 1, 0)))), 1e-12) << "joint " << j;
        EXPECT_LT(gap(z, mirrored(pr.rotate(Vec3(0, 0, 1)))), 1e-12) << "joint " << j;
        EXPECT_LT(gap(pl.rotate(Vec3(1, 0, 0)), glm::cross(y, z)), 1e-12) << "joint " << j;
    }
    // The left wrist's +X (OpenXR) points to its thumb side, as the right's points away.
    const Vec3 thumb_dir = l.bone[kThumb][0].position - l.world_from_wrist.position;
    EXPECT_GT(glm::dot(xr_l[1].world_from_joint.rotate(Vec3(1, 0, 0)), thumb_dir), 0.0);
    EXPECT_LT(glm::dot(xr_r[1].world_from_joint.rotate(Vec3(1, 0, 0)),
                       r.bone[kThumb][0].position - r.world_from_wrist.position),
              0.0);
}

// Every scenario played by the left hand (`?side=left`) gives, tick for tick, the mirror image
// of the right hand's run: objects, sensors, states, corrected joints, within 1e-9.
class Mirrored : public ::testing::TestWithParam<std::tuple<std::string_view, Mode>> {};

TEST_P(Mirrored, TheLeftHandsRunIsTheMirrorImageOfTheRightHands) {
    const auto [name, mode] = GetParam();
    DeviceRunner right(sim::makeScenario(name, Side::Right), mode, DeviceRunner::Rates{});
    DeviceRunner left(sim::makeScenario(name, Side::Left), mode, DeviceRunner::Rates{});
    ASSERT_EQ(left.model.hands[0].side, Side::Left);
    const double end = right.scenario->duration();
    double moved = 0.0;
    while (right.time() < end) {
        right.tick();
        left.tick();
        for (std::size_t o = 0; o < right.state.objects.size(); ++o) {
            const Pose& pr = right.state.objects[o].world_from_object;
            const Pose& pl = left.state.objects[o].world_from_object;
            ASSERT_LT(gap(pl.position, mirrored(pr.position)), 1e-9) << "t=" << right.time();
            ASSERT_LT(glm::length(vectorFromRotation(pl.orientation *
                                                     glm::conjugate(mirrored(pr).orientation))),
                      1e-9)
                << "t=" << right.time();
            ASSERT_LT(gap(left.result.objects[o].angular_increment,
                          mirroredAxial(right.result.objects[o].angular_increment)),
                      1e-9);
            moved = std::max(
                moved, gap(pr.position, right.scenario->scene()[o].world_from_object.position));
        }
        for (int s = 0; s < right.result.hands[0].sensor_count; ++s) {
            const SensorResult& a = right.result.hands[0].sensors[static_cast<std::size_t>(s)];
            const SensorResult& b = left.result.hands[0].sensors[static_cast<std::size_t>(s)];
            ASSERT_EQ(a.state, b.state) << "sensor " << s << " t=" << right.time();
            ASSERT_EQ(a.transition, b.transition) << "sensor " << s << " t=" << right.time();
            ASSERT_LT(gap(b.corrected_centre, mirrored(a.corrected_centre)), 1e-9);
            ASSERT_LT(gap(b.displayed_centre, mirrored(a.displayed_centre)), 1e-9);
        }
        for (int j = 0; j < kJoints; ++j) {
            ASSERT_NEAR(left.result.hands[0].corrected_angles[static_cast<std::size_t>(j)],
                        right.result.hands[0].corrected_angles[static_cast<std::size_t>(j)], 1e-9)
                << "joint " << j << " t=" << right.time();
        }
    }
    EXPECT_GT(moved, 0.001) << "the scenario moved something";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Mirrored,
                         ::testing::Values(std::make_tuple("roll-sphere", Mode::Contact),
                                           std::make_tuple("orient-cylinder", Mode::Contact),
                                           std::make_tuple("pinch-translate", Mode::Contact),
                                           std::make_tuple("press-release", Mode::Contact),
                                           std::make_tuple("press-two-boxes", Mode::Contact),
                                           std::make_tuple("slide-sphere", Mode::Contact),
                                           std::make_tuple("grasp-and-carry", Mode::Coupled)),
                         [](const auto& param_info) {
                             std::string name(std::get<0>(param_info.param));
                             for (char& c : name) {
                                 c = c == '-' ? '_' : c;
                             }
                             return name;
                         });

} // namespace
} // namespace handd::model
