// A sensor touching several objects: it keeps a contact with each, pushes each, and is
// corrected out of all of them (or, when they pinch it, flagged where it is least inside).
// links: handd_sim
#include <gtest/gtest.h>

#include "model/posture.hpp"
#include "tests/unit/harness/model_harness.hpp"

namespace handd::model {
namespace {

using handd::testing::DeviceRunner;

constexpr int kTip = fingerSensorIndex(kIndex, 2);

TEST(SeveralObjects, OneFingertipOnTheSeamOfTwoBoxesPushesBoth) {
    DeviceRunner run("press-two-boxes", Mode::Contact, DeviceRunner::Rates{});
    ASSERT_EQ(run.state.objects.size(), 2u);
    std::array<Vec3, 2> start{}, push{};
    std::array<double, 2> pushed{};
    for (std::size_t o = 0; o < 2; ++o) {
        start[o] = run.state.objects[o].world_from_object.position;
    }
    int both = 0;
    double worst = 0.0;
    while (run.time() < run.scenario->duration()) {
        run.tick();
        const SensorResult& tip = run.result.hands[0].sensors[kTip];
        if (tip.state != SensorState::Free && tip.also_count == 1) {
            ++both;
            EXPECT_NE(tip.also[0].object_id, tip.object_id);
        }
        if (!tip.limit_reached) {
            worst = std::max(worst, tip.residual_penetration);
        }
        for (std::size_t o = 0; o < 2; ++o) {
            const Pose& pose = run.state.objects[o].world_from_object;
            // Each box's pressed face has the outward normal local +z: pushing is along -z.
            push[o] = pose.rotate(Vec3(0, 0, -1));
            const double along = glm::dot(pose.position - start[o], push[o]);
            ASSERT_GE(along, pushed[o] - 1e-6) << "box " << o << " pulled back at " << run.time();
            pushed[o] = std::max(pushed[o], along);
        }
    }
    EXPECT_GT(both, 500) << "ticks in contact with both boxes";
    EXPECT_LE(worst, 0.0005) << "the displayed tip is out of both";
    // Nearly symmetric about the seam: both go the same way by about the same amount.
    EXPECT_GT(pushed[0], 0.005);
    EXPECT_NEAR(pushed[0], pushed[1], 1e-6);
}

// Two boxes closer together than the tip's diameter, on either side of it: no posture clears
// both, so the tip is left where it is least inside either and flagged.
TEST(SeveralObjects, APinchedSensorIsLeftLeastInsideAndFlagged) {
    const HandGeometry hand = HandGeometry::defaults();
    JointAngles angles{};
    angles[jointIndex(kIndex, kFlex0)] = 0.4;
    angles[jointIndex(kIndex, kFlex1)] = 0.3;
    const Vec3 tip = sensorCentre(hand, Pose{}, angles, kTip);
    std::vector<Object> boxes(2);
    for (int side = 0; side < 2; ++side) {
        Object& b = boxes[static_cast<std::size_t>(side)];
        b.id = 10 + side;
        b.shape.kind = ShapeKind::Box;
        b.shape.half_extents = Vec3(0.01, 0.015, 0.015);
        // Faces 5 mm either side of the tip along x: 3 mm into an 8 mm sensor each.
        b.world_from_object.position = tip + Vec3((side == 0 ? 1.0 : -1.0) * 0.015, 0.0, 0.0);
    }
    std::array<PostureTarget, kMaxSensors> targets{};
    targets[kTip] = PostureTarget{SensorState::Correction, 0, tip, {1}, 1};
    JointAngles corrected{};
    PostureOutcome outcome;
    correctPosture(hand, Pose{}, angles, boxes,
                   std::span<const PostureTarget>(targets.data(), hand.sensor_count), 1e-5,
                   corrected, outcome);
    EXPECT_TRUE(outcome.limit_reached[kTip]);
    const Vec3 after = sensorCentre(hand, Pose{}, corrected, kTip);
    const double inside =
        0.008 - std::min(signedDistance(boxes[0], after), signedDistance(boxes[1], after));
    EXPECT_GT(inside, 0.0);
    EXPECT_LE(inside, 0.003 + 1e-9) << "never deeper than measured";
}

} // namespace
} // namespace handd::model
