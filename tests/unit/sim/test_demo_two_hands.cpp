// demo-two-hands: the three two-hand scenarios in turn, each at its station as it plays alone.
// links: handd_sim
// shards: 3
#include <gtest/gtest.h>

#include <string_view>

#include "model/motion.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

// Each part's object ends where the part alone leaves it, moved to the part's station (60 cm
// along x per part); the hands hop between stations open, so no part disturbs another's.
TEST(DemoTwoHands, EachPartEndsAsItDoesAloneAtItsStation) {
    handd::testing::ScenarioRunner demo("demo-two-hands");
    ASSERT_EQ(demo.model.hand_count, 2);
    EXPECT_EQ(demo.model.hands[0].side, Side::Right);
    EXPECT_EQ(demo.model.hands[1].side, Side::Left);
    EXPECT_EQ(demo.model.hands[0].sensor_count, kMaxSensors) << "box-carry's palm sensors";
    const std::array<std::string_view, 3> parts{"hand-over", "box-carry", "roll-held"};
    double start = 0.0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        SCOPED_TRACE(parts[i]);
        handd::testing::ScenarioRunner alone(parts[i]);
        const double end = alone.scenario->duration();
        alone.runUntil(end - 0.01);
        demo.runUntil(start + end - 0.01);
        start += end;
        const Pose& a = alone.state.objects[0].world_from_object;
        const Pose& d = demo.state.objects[i].world_from_object;
        EXPECT_EQ(demo.state.objects[i].id, static_cast<int>(10 * (i + 1) + 1));
        EXPECT_LT(glm::length(d.position - (a.position + Vec3(0.6 * static_cast<double>(i), 0, 0))),
                  1e-6);
        EXPECT_LT(glm::length(vectorFromRotation(d.orientation * glm::conjugate(a.orientation))),
                  1e-6);
        EXPECT_GT(glm::length(a.position - alone.scenario->scene()[0].world_from_object.position) +
                      glm::length(vectorFromRotation(a.orientation)),
                  0.1)
            << "the part moved its object";
    }
    EXPECT_NEAR(start, demo.scenario->duration(), 1e-12);
}

// demo-tour, what `make run` plays: the one-hand parts with the left hand waiting aside (it
// touches nothing), then the two-hand parts, each object moved by its part as when the part
// plays alone (within 1 mm). The one-hand parts' hand carries palm sensors here, which those
// parts do not touch with.
TEST(DemoTour, OneHandPartsWithTheLeftHandAsideThenTheTwoHandParts) {
    handd::testing::ScenarioRunner tour("demo-tour");
    ASSERT_EQ(tour.model.hand_count, 2);
    const std::array<std::string_view, 7> parts{
        "roll-sphere", "orient-cylinder", "press-release", "grasp-and-carry",
        "hand-over",   "box-carry",       "roll-held"};
    double start = 0.0;
    std::size_t object = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        SCOPED_TRACE(parts[i]);
        handd::testing::ScenarioRunner alone(parts[i]);
        const double end = alone.scenario->duration();
        const bool one_hand = alone.model.hand_count == 1;
        while (tour.time() < start + end - 0.01) {
            tour.tick();
            if (one_hand) {
                for (int s = 0; s < tour.result.hands[1].sensor_count; ++s) {
                    ASSERT_EQ(tour.result.hands[1].sensors[static_cast<std::size_t>(s)].state,
                              SensorState::Free)
                        << "the waiting hand touches nothing, at " << tour.time();
                }
            }
        }
        alone.runUntil(end - 0.01);
        start += end;
        for (std::size_t k = 0; k < alone.state.objects.size(); ++k, ++object) {
            const Pose& a = alone.state.objects[k].world_from_object;
            const Pose& d = tour.state.objects[object].world_from_object;
            EXPECT_LT(
                glm::length(d.position - (a.position + Vec3(0.6 * static_cast<double>(i), 0, 0))),
                1e-3);
        }
    }
    EXPECT_NEAR(start, tour.scenario->duration(), 1e-12);
}

} // namespace
} // namespace handd::model
