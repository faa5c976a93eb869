// The interactive grasping automaton: durable-contact and release timings, carrying.
// links: handd_sim
#include <gtest/gtest.h>

#include "daemon/sim/pinch.hpp"
#include "daemon/sim/script.hpp"
#include "model/grasp.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

using handd::testing::ScenarioRunner;

TEST(GraspAutomaton, TimingsOfDurableContactAndRelease) {
    Params params;
    GraspMemory g;
    const GraspEvidence none{false, false};
    const GraspEvidence near{true, false};
    const GraspEvidence held{true, true};
    updateGrasp(g, none, 0.0, params);
    EXPECT_EQ(g.state, GraspState::FreeHand);
    updateGrasp(g, near, 0.001, params);
    EXPECT_EQ(g.state, GraspState::Grasping);
    // Contact from 0.010 s: secure once it has lasted 150 ms, not a tick before.
    updateGrasp(g, held, 0.010, params);
    updateGrasp(g, held, 0.159, params);
    EXPECT_EQ(g.state, GraspState::Grasping);
    updateGrasp(g, held, 0.160, params);
    EXPECT_EQ(g.state, GraspState::SecureGrasp);
    // A break shorter than 50 ms keeps it; a longer one releases it.
    updateGrasp(g, near, 0.200, params);
    updateGrasp(g, near, 0.249, params);
    EXPECT_EQ(g.state, GraspState::SecureGrasp);
    updateGrasp(g, held, 0.250, params);
    updateGrasp(g, near, 0.300, params);
    updateGrasp(g, near, 0.349, params);
    EXPECT_EQ(g.state, GraspState::SecureGrasp);
    updateGrasp(g, near, 0.351, params);
    EXPECT_EQ(g.state, GraspState::Grasping);
    updateGrasp(g, none, 0.352, params);
    EXPECT_EQ(g.state, GraspState::FreeHand);
}

TEST(GraspAutomaton, InterruptedContactRestartsTheDurableClock) {
    Params params;
    GraspMemory g;
    updateGrasp(g, {true, true}, 0.0, params);
    updateGrasp(g, {true, true}, 0.1, params);
    updateGrasp(g, {true, false}, 0.11, params);
    updateGrasp(g, {true, true}, 0.12, params);
    updateGrasp(g, {true, true}, 0.26, params);
    EXPECT_EQ(g.state, GraspState::Grasping);
    updateGrasp(g, {true, true}, 0.27, params);
    EXPECT_EQ(g.state, GraspState::SecureGrasp);
}

// Through the whole model: thumb + index grip, then the secure grasp follows T_durable.
TEST(GraspInModel, SecureAfterDurableContactAndCarriedWithTheWrist) {
    for (Mode mode : {Mode::Coupled, Mode::Grasp}) {
        ScenarioRunner run("grasp-and-carry", mode);
        double both_since = -1.0;
        double secure_at = -1.0;
        while (secure_at < 0.0 && run.time() < 1.2) {
            run.tick();
            const bool both = run.result.hands[0].sensors[fingerSensorIndex(kThumb, 2)].state !=
                                  SensorState::Free &&
                              run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)].state !=
                                  SensorState::Free;
            if (both && both_since < 0.0) {
                both_since = run.result.time_s;
            }
            if (run.result.objects[0].grasp == GraspState::SecureGrasp) {
                secure_at = run.result.time_s;
            }
        }
        ASSERT_GE(both_since, 0.0);
        ASSERT_GE(secure_at, 0.0);
        EXPECT_NEAR(secure_at - both_since, 0.150, 0.0015);

        // While the wrist travels 10 cm and turns, the object keeps its place in the hand.
        run.runUntil(1.2);
        const Pose wrist_from_object_before = run.state.hands[0].prev_world_from_wrist.inverse() *
                                              run.state.objects[0].world_from_object;
        const Vec3 world_before = run.state.objects[0].world_from_object.position;
        run.runUntil(3.0);
        ASSERT_EQ(run.result.objects[0].grasp, GraspState::SecureGrasp);
        const Pose wrist_from_object_after = run.state.hands[0].prev_world_from_wrist.inverse() *
                                             run.state.objects[0].world_from_object;
        EXPECT_LT(glm::length(wrist_from_object_after.position - wrist_from_object_before.position),
                  0.001);
        EXPECT_GT(glm::length(run.state.objects[0].world_from_object.position - world_before),
                  0.04);

        // Opening the fingers releases it 50 ms after the contact is lost; it stays put.
        double lost_at = -1.0;
        double released_at = -1.0;
        while (released_at < 0.0 && run.time() < 4.5) {
            run.tick();
            const bool thumb = run.result.hands[0].sensors[fingerSensorIndex(kThumb, 2)].state !=
                               SensorState::Free;
            if (!thumb && lost_at < 0.0) {
                lost_at = run.result.time_s;
            }
            if (run.result.objects[0].grasp != GraspState::SecureGrasp) {
                released_at = run.result.time_s;
            }
        }
        ASSERT_GE(lost_at, 0.0);
        ASSERT_GE(released_at, 0.0);
        EXPECT_NEAR(released_at - lost_at, 0.050, 0.0015);
        const Vec3 left_at = run.state.objects[0].world_from_object.position;
        run.runUntil(run.scenario->duration());
        EXPECT_LT(glm::length(run.state.objects[0].world_from_object.position - left_at), 1e-3);
    }
}

// Once secure, a wrist jump with the fingers thrown open carries the object in the modes
// that honour the grasp (it is released only after T_release), and not in contact mode.
TEST(GraspInModel, OnlyGraspingModesCarryASecureGrasp) {
    for (Mode mode : {Mode::Contact, Mode::Coupled, Mode::Grasp}) {
        ScenarioRunner run("grasp-and-carry", mode);
        run.runUntil(1.1);
        ASSERT_EQ(run.result.objects[0].grasp, GraspState::SecureGrasp);
        const Vec3 before = run.state.objects[0].world_from_object.position;
        TickInput input;
        input.time_s = run.time();
        input.world_from_tracker = Pose{Vec3(0.0, 0.0, -0.05), Quat(1, 0, 0, 0)};
        input.measured = JointAngles{}; // flat hand: every sensor leaves the object
        step(run.model, run.state, input, run.result);
        const double moved = glm::length(run.state.objects[0].world_from_object.position - before);
        if (mode == Mode::Contact) {
            EXPECT_EQ(moved, 0.0);
        } else {
            EXPECT_NEAR(moved, 0.05, 1e-9);
        }
    }
}

// Coupled mode: a secure grasp carries the object while finger rolling still turns it.
TEST(GraspInModel, CoupledCarriesWhileFingersStillTurnTheObject) {
    const auto makeScript = [] {
        const sim::Pinch pinch = sim::makePinch(HandGeometry::defaults(), 0.025);
        auto script = std::make_unique<sim::ScriptedScenario>();
        script->name_ = "carry-and-roll";
        script->base_angles = pinch.angles;
        script->tracks.push_back({pinch.open, {{0.0, 0.010}, {0.6, -0.0025}}});
        script->tracks.push_back({pinch.roll, {{1.0, 0.0}, {2.0, 0.008}}});
        script->path = {{1.0, Vec3(0.0), Vec3(0.0)}, {2.0, Vec3(0.0, 0.08, 0.0), Vec3(0.0)}};
        Object ball;
        ball.shape.radius = pinch.radius;
        ball.world_from_object.position = pinch.centre;
        script->scene_.push_back(ball);
        script->duration_ = 2.5;
        return script;
    };

    for (Mode mode : {Mode::Coupled, Mode::Grasp}) {
        ScenarioRunner run("still-hand", mode);
        run.scenario = makeScript();
        run.state = makeState(run.model, run.scenario->scene());
        run.result = makeResult(run.state);
        run.runUntil(1.0);
        ASSERT_EQ(run.result.objects[0].grasp, GraspState::SecureGrasp);
        const Pose start = run.state.objects[0].world_from_object;
        run.runUntil(2.0);
        const Pose end = run.state.objects[0].world_from_object;
        // Carried along with the wrist's 8 cm ...
        EXPECT_NEAR(end.position.y - start.position.y, 0.08, 0.004);
        const double turn =
            glm::length(vectorFromRotation(end.orientation * glm::conjugate(start.orientation)));
        if (mode == Mode::Coupled) {
            EXPECT_GT(turn, 0.2); // ... and turned by the fingers.
        } else {
            EXPECT_LT(turn, 1e-9); // grasp mode: the fingers move nothing.
        }
    }
}

} // namespace
} // namespace handd::model
