// Two hands against one scene: each rule of docs/model.md's "Two hands", decided case by case.
// links: handd_sim
#include <gtest/gtest.h>

#include <cstring>

#include "daemon/sim/pinch.hpp"
#include "model/grasp.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const Vec3& a, const Vec3& b) {
    return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}

// A second hand that touches nothing changes nothing of the first's: every field of hand 0
// and of the objects, bit for bit, through a scenario that grasps and carries.
TEST(TwoHands, ASecondHandFarAwayLeavesTheFirstBitForBit) {
    for (const Mode mode : {Mode::Contact, Mode::Coupled, Mode::Grasp}) {
        SCOPED_TRACE(static_cast<int>(mode));
        handd::testing::ScenarioRunner one("grasp-and-carry", mode);
        Model model = one.model;
        model.hands[1] = HandGeometry::defaults(false, Side::Left);
        model.hand_count = 2;
        State state = makeState(model, one.scenario->scene());
        TickResult result = makeResult(state);
        ASSERT_EQ(result.hand_count, 2);
        bool secure = false;
        while (one.time() < 3.0) {
            std::array<TickInput, 2> inputs{};
            inputs[0].time_s = inputs[1].time_s = one.time();
            inputs[0].world_from_tracker = one.scenario->worldFromTracker(one.time());
            inputs[0].measured = one.scenario->angles(one.time());
            inputs[1].world_from_tracker.position = Vec3(50.0, 0.0, 0.0);
            one.tick();
            step(model, state, inputs, result);
            const HandResult& a = one.result.hands[0];
            const HandResult& b = result.hands[0];
            for (int j = 0; j < kJoints; ++j) {
                ASSERT_TRUE(same(a.corrected_angles[j], b.corrected_angles[j])) << j;
            }
            for (int s = 0; s < a.sensor_count; ++s) {
                const SensorResult& x = a.sensors[static_cast<std::size_t>(s)];
                const SensorResult& y = b.sensors[static_cast<std::size_t>(s)];
                ASSERT_EQ(x.state, y.state) << s;
                ASSERT_TRUE(same(x.corrected_centre, y.corrected_centre)) << s;
                ASSERT_TRUE(same(x.displacement, y.displacement)) << s;
            }
            for (std::size_t o = 0; o < one.result.objects.size(); ++o) {
                const ObjectResult& x = one.result.objects[o];
                const ObjectResult& y = result.objects[o];
                ASSERT_TRUE(same(x.world_from_object.position, y.world_from_object.position));
                ASSERT_EQ(x.grasp, y.grasp);
                ASSERT_EQ(x.hand, y.hand);
                secure = secure || y.grasp == GraspState::SecureGrasp;
            }
            for (const SensorResult& s : result.hands[1].sensors) {
                ASSERT_EQ(s.state, SensorState::Free);
            }
        }
        if (mode != Mode::Contact) {
            EXPECT_TRUE(secure) << "the scenario reached a secure grasp, held by hand 0";
        }
    }
}

// A slab, both hands flat inside it: its motion is the mean of every contact's displacement,
// those of hand 1 included (Torsor::Mean), and differs from what hand 0 alone gives it.
TEST(TwoHands, AnObjectMovesByTheContactsOfBothHands) {
    Model model;
    model.hands[0] = HandGeometry::defaults();
    model.hands[1] = HandGeometry::defaults(false, Side::Left);
    model.hand_count = 2;
    model.params.mode = Mode::Contact;
    Object slab;
    slab.id = 7;
    slab.shape.kind = ShapeKind::Box;
    slab.shape.half_extents = Vec3(0.5, 0.2, 0.018);
    slab.world_from_object.position = Vec3(0.15, 0.1, 0.014);
    State state = makeState(model, {slab});
    TickResult result = makeResult(state);
    std::array<TickInput, 2> inputs{};
    inputs[1].world_from_tracker.position = Vec3(0.3, 0.0, 0.0);
    int both_emitting = 0;
    for (int i = 0; i < 40; ++i) {
        inputs[0].time_s = inputs[1].time_s = i * 1e-3;
        // Hand 0 sways along x, hand 1 along y: their displacements differ.
        inputs[0].world_from_tracker.position = Vec3((i % 2) * 2e-4, 0.0, 0.0);
        inputs[1].world_from_tracker.position = Vec3(0.3, (i % 3) * 2e-4, 0.0);
        const Vec3 before = state.objects[0].world_from_object.position;
        step(model, state, inputs, result);
        Vec3 sum(0.0);
        int contacts = 0;
        std::array<int, 2> emitting{};
        for (int h = 0; h < 2; ++h) {
            for (int s = 0; s < result.hands[static_cast<std::size_t>(h)].sensor_count; ++s) {
                const SensorResult& r =
                    result.hands[static_cast<std::size_t>(h)].sensors[static_cast<std::size_t>(s)];
                if (r.state != SensorState::Free && r.transition != Transition::B &&
                    r.displacement != Vec3(0.0)) {
                    sum += r.displacement;
                    ++contacts;
                    ++emitting[static_cast<std::size_t>(h)];
                }
            }
        }
        both_emitting += emitting[0] > 0 && emitting[1] > 0;
        if (contacts > 0) {
            const Vec3 expected = model.params.kt * sum / static_cast<double>(contacts);
            const Vec3 moved = state.objects[0].world_from_object.position - before;
            EXPECT_NEAR(moved.x, expected.x, 1e-12) << "tick " << i;
            EXPECT_NEAR(moved.y, expected.y, 1e-12) << "tick " << i;
            EXPECT_NEAR(moved.z, expected.z, 1e-12) << "tick " << i;
        }
    }
    EXPECT_GT(both_emitting, 10) << "both hands pushed the slab on many ticks";
}

// Each hand pinches one sphere from its own side: the pinch of hand h puts the sphere at
// `centre` when the wrist stands at world_from_wrist(h).
struct TwoPinches {
    Model model;
    State state;
    TickResult result;
    sim::Pinch pinch[2];
    Pose world_from_wrist[2];
    double t = 0.0;

    explicit TwoPinches(Mode mode) {
        model.hands[0] = HandGeometry::defaults();
        model.hands[1] = HandGeometry::defaults(false, Side::Left);
        model.hand_count = 2;
        model.params.mode = mode;
        Object sphere;
        sphere.id = 3;
        sphere.shape.kind = ShapeKind::Sphere;
        sphere.shape.radius = 0.025;
        state = makeState(model, {sphere});
        result = makeResult(state);
        for (std::size_t h = 0; h < 2; ++h) {
            pinch[h] = sim::makePinch(model.hands[h], 0.025);
            const Pose wrist_from_sphere{pinch[h].centre, pinch[h].orientation};
            // Hand 1 comes from the other side: its pinch turned half a turn about z.
            const Pose world_from_sphere{Vec3(0.0), h == 0 ? Quat(1, 0, 0, 0) : Quat(0, 0, 0, 1)};
            world_from_wrist[h] = world_from_sphere * wrist_from_sphere.inverse();
        }
    }
    // Hand h's posture `squeeze` metres inside the sphere (< 0 opens it).
    JointAngles posture(std::size_t h, double squeeze) const {
        JointAngles a = pinch[h].angles;
        for (int j = 0; j < kJoints; ++j) {
            a[j] -= squeeze * pinch[h].open[j];
        }
        return a;
    }
    void tick(double squeeze0, double squeeze1, const Vec3& move0 = Vec3(0.0),
              const Vec3& move1 = Vec3(0.0)) {
        std::array<TickInput, 2> in{};
        for (std::size_t h = 0; h < 2; ++h) {
            in[h].time_s = t;
            in[h].world_from_tracker = world_from_wrist[h];
            in[h].world_from_tracker.position += h == 0 ? move0 : move1;
            in[h].measured = posture(h, h == 0 ? squeeze0 : squeeze1);
        }
        step(model, state, in, result);
        t += 1e-3;
    }
    const ObjectResult& sphere() const { return result.objects[0]; }
};

// The hand-over: hand 0 holds the sphere; hand 1 pinches it too and waits in GRASPING while
// hand 0 holds; hand 0 opens, and the tick its grasp ends hand 1's begins: on every tick one
// hand holds it, and after the exchange it follows hand 1's wrist.
TEST(TwoHands, ASecureGraspBelongsToOneHandAndPassesWithoutADrop) {
    TwoPinches run(Mode::Grasp);
    for (int i = 0; i < 300; ++i) {
        run.tick(0.002, -0.01);
    }
    ASSERT_EQ(run.sphere().grasp, GraspState::SecureGrasp);
    ASSERT_EQ(run.sphere().hand, 0);
    for (int i = 0; i < 300; ++i) {
        run.tick(0.002, 0.002);
        ASSERT_EQ(run.sphere().grasp, GraspState::SecureGrasp);
        ASSERT_EQ(run.sphere().hand, 0) << "hand 1 may not take what hand 0 holds";
    }
    EXPECT_EQ(run.state.hands[1].grasp[0].state, GraspState::Grasping);
    int passes = 0;
    int last = 0;
    for (int i = 0; i < 200; ++i) {
        run.tick(-0.01, 0.002);
        ASSERT_EQ(run.sphere().grasp, GraspState::SecureGrasp) << "never dropped, tick " << i;
        passes += run.sphere().hand != last;
        last = run.sphere().hand;
    }
    EXPECT_EQ(last, 1);
    EXPECT_EQ(passes, 1);
    // Carried by hand 1's wrist now, not by hand 0's.
    const Vec3 before = run.state.objects[0].world_from_object.position;
    for (int i = 1; i <= 100; ++i) {
        run.tick(-0.01, 0.002, Vec3(0.0, 0.0, -0.001 * i), Vec3(0.0, 0.0, 0.001 * i));
    }
    const Vec3 moved = run.state.objects[0].world_from_object.position - before;
    EXPECT_NEAR(moved.z, 0.1, 1e-9);
}

// Both hands close on a free sphere on the same tick: hand 0, the first, holds it, and hand 1
// waits; neither holds it on a tick when the other does.
TEST(TwoHands, TwoHandsClosingTogetherGiveTheGraspToTheFirst) {
    TwoPinches run(Mode::Grasp);
    for (int i = 0; i < 400; ++i) {
        run.tick(0.002, 0.002);
        const bool zero = run.state.hands[0].grasp[0].state == GraspState::SecureGrasp;
        const bool one = run.state.hands[1].grasp[0].state == GraspState::SecureGrasp;
        ASSERT_FALSE(zero && one) << "tick " << i;
    }
    EXPECT_EQ(run.sphere().grasp, GraspState::SecureGrasp);
    EXPECT_EQ(run.sphere().hand, 0);
    EXPECT_EQ(run.state.hands[1].grasp[0].state, GraspState::Grasping);
}

// The other hand's fingers act in the holder's frame: hand 0 holds the sphere and carries it;
// hand 1, touching it, moves rigidly with hand 0's wrist, so in the holder's frame it does not
// move, transmits nothing, and the sphere stays where hand 0 holds it. Read in the world
// frame, hand 1's motion would have pushed it.
TEST(TwoHands, TheOtherHandActsOnAHeldObjectInTheHoldersFrame) {
    TwoPinches run(Mode::Coupled);
    for (int i = 0; i < 300; ++i) {
        run.tick(0.002, -0.01);
    }
    ASSERT_EQ(run.sphere().hand, 0);
    for (int i = 0; i < 100; ++i) {
        run.tick(0.002, 0.001);
    }
    ASSERT_EQ(run.sphere().hand, 0);
    ASSERT_NE(run.result.hands[1].sensors[fingerSensorIndex(kIndex, 2)].state, SensorState::Free);
    const Pose wrist_from_sphere =
        run.state.hands[0].world_from_wrist.inverse() * run.state.objects[0].world_from_object;
    for (int i = 1; i <= 200; ++i) {
        const Vec3 along(0.0, 0.0, 0.0005 * i);
        run.tick(0.002, 0.001, along, along);
        ASSERT_EQ(run.sphere().hand, 0);
        for (int s = 0; s < run.result.hands[1].sensor_count; ++s) {
            const SensorResult& r = run.result.hands[1].sensors[static_cast<std::size_t>(s)];
            ASSERT_LT(glm::length(r.displacement), 1e-9) << "sensor " << s << " tick " << i;
        }
    }
    const Pose after =
        run.state.hands[0].world_from_wrist.inverse() * run.state.objects[0].world_from_object;
    EXPECT_LT(glm::length(after.position - wrist_from_sphere.position), 1e-9);
    EXPECT_GT(run.state.objects[0].world_from_object.position.z, 0.09);
}

// The automaton's rule for a hand whose object another hand holds: its durable-contact clock
// runs, it stays GRASPING, and it is SECURE the first tick the other lets go.
TEST(TwoHands, AHandWaitsInGraspingWhileAnotherHolds) {
    Params params;
    GraspMemory g;
    GraspEvidence held_elsewhere{true, true, true};
    updateGrasp(g, held_elsewhere, 0.0, params);
    updateGrasp(g, held_elsewhere, 0.5, params);
    EXPECT_EQ(g.state, GraspState::Grasping);
    EXPECT_EQ(g.durable_since, 0.0);
    updateGrasp(g, GraspEvidence{true, true, false}, 0.501, params);
    EXPECT_EQ(g.state, GraspState::SecureGrasp);
}

} // namespace
} // namespace handd::model
