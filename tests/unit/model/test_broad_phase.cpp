// The broad phase leaves results bit-for-bit as they were, and culls far objects.
// links: handd_sim
// shards: 6
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "daemon/sim/scenario.hpp"
#include "model/broad_phase.hpp"
#include "tests/unit/harness/grid_sweep.hpp"
#include "tests/unit/harness/object_grid.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

// Bitwise equality of doubles (so -0 differs from +0 and NaN equals itself).
bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const Vec3& a, const Vec3& b) {
    return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(const Quat& a, const Quat& b) {
    return same(a.w, b.w) && same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(const ContactProfile& a, const ContactProfile& b) {
    return same(a.fc, b.fc) && same(a.fn, b.fn) && same(a.ft, b.ft) && same(a.ft_norm, b.ft_norm) &&
           same(a.ft_reference_norm, b.ft_reference_norm) && same(a.fc_reference, b.fc_reference) &&
           same(a.mu, b.mu);
}

// Every field of a tick's result, bit for bit; the first difference's name, or "".
std::string difference(const TickResult& ta, const TickResult& tb) {
    if (ta.hand_count != tb.hand_count) {
        return "hand count";
    }
    for (int h = 0; h < ta.hand_count; ++h) {
        const HandResult& a = ta.hands[static_cast<std::size_t>(h)];
        const HandResult& b = tb.hands[static_cast<std::size_t>(h)];
        for (int j = 0; j < kJoints; ++j) {
            if (!same(a.corrected_angles[j], b.corrected_angles[j])) {
                char text[128];
                std::snprintf(text, sizeof text, "corrected angle %d: %.17g vs %.17g", j,
                              a.corrected_angles[j], b.corrected_angles[j]);
                return text;
            }
        }
        for (int s = 0; s < a.sensor_count; ++s) {
            const SensorResult& x = a.sensors[static_cast<std::size_t>(s)];
            const SensorResult& y = b.sensors[static_cast<std::size_t>(s)];
            const std::string at =
                "hand " + std::to_string(h) + " sensor " + std::to_string(s) + ": ";
            if (x.state != y.state || x.transition != y.transition || x.object != y.object ||
                x.object_id != y.object_id || x.limit_reached != y.limit_reached ||
                x.also_count != y.also_count) {
                return at + "state, transition, object or flags";
            }
            if (!same(x.corrected_centre, y.corrected_centre) || !same(x.normal, y.normal) ||
                !same(x.displayed_centre, y.displayed_centre) ||
                !same(x.displacement, y.displacement) ||
                !same(x.residual_penetration, y.residual_penetration) ||
                !same(x.profile, y.profile)) {
                return at + "geometry";
            }
            for (int k = 0; k < x.also_count; ++k) {
                const ContactResult& p = x.also[static_cast<std::size_t>(k)];
                const ContactResult& q = y.also[static_cast<std::size_t>(k)];
                if (p.state != q.state || p.transition != q.transition || p.object != q.object ||
                    !same(p.corrected_centre, q.corrected_centre) || !same(p.normal, q.normal) ||
                    !same(p.displacement, q.displacement) || !same(p.profile, q.profile)) {
                    return at + "further contact " + std::to_string(k);
                }
            }
        }
    }
    if (ta.objects.size() != tb.objects.size()) {
        return "object count";
    }
    for (std::size_t o = 0; o < ta.objects.size(); ++o) {
        const ObjectResult& x = ta.objects[o];
        const ObjectResult& y = tb.objects[o];
        if (x.id != y.id || x.grasp != y.grasp || x.hand != y.hand ||
            !same(x.world_from_object.position, y.world_from_object.position) ||
            !same(x.world_from_object.orientation, y.world_from_object.orientation) ||
            !same(x.linear_increment, y.linear_increment) ||
            !same(x.angular_increment, y.angular_increment)) {
            return "object " + std::to_string(o);
        }
    }
    return "";
}

std::vector<Object> grid(int cols, int rows) {
    return handd::testing::objectGrid(cols, rows);
}

// The same scene stepped with the broad phase and, as the reference, without.
struct CulledAndReference {
    State culled;
    State reference;
    TickResult a;
    TickResult b;
    CulledAndReference(const Model& model, const std::vector<Object>& scene)
        : culled(makeState(model, scene))
        , reference(makeState(model, scene)) {
        reference.broad_phase = false;
        a = makeResult(culled);
        b = makeResult(reference);
    }
};

// A secure grasp set from outside the step, listed as the step lists the grasps it makes.
void forceSecureGrasp(State& state, int o) {
    const auto i = static_cast<std::size_t>(o);
    state.hands[0].grasp[i].state = GraspState::SecureGrasp;
    if (state.in_grasping[i] == 0) {
        state.in_grasping[i] = 1;
        state.grasping[static_cast<std::size_t>(state.grasping_count++)] = o;
    }
}

// The scene with enough objects far away (3 m on) that the step uses the grid.
std::vector<Object> padded(std::vector<Object> scene, bool pad) {
    for (int i = 0; pad && scene.size() < kGridObjects + 44; ++i) {
        Object o;
        o.id = 1000 + i;
        o.shape.radius = 0.01;
        o.world_from_object.position = Vec3(3.0 + 0.05 * (i % 17), 0.05 * (i / 17), 0.0);
        scene.push_back(o);
    }
    return scene;
}

void expectSameAsEveryObject(Mode mode, std::vector<Object> scene, int ticks) {
    Model model;
    model.hands[0] = HandGeometry::defaults(true);
    model.params.mode = mode;
    State culled = makeState(model, scene);
    State reference = makeState(model, std::move(scene));
    reference.broad_phase = false;
    TickResult a = makeResult(culled);
    TickResult b = makeResult(reference);
    int touching = 0;
    int fewest = static_cast<int>(culled.objects.size());
    for (int i = 0; i < ticks; ++i) {
        const TickInput input = handd::testing::gridSweep(i);
        step(model, culled, input, a);
        step(model, reference, input, b);
        const std::string diff = difference(a, b);
        ASSERT_EQ(diff, "") << "tick " << i;
        for (int s = 0; s < a.hands[0].sensor_count; ++s) {
            touching += a.hands[0].sensors[static_cast<std::size_t>(s)].state != SensorState::Free;
        }
        fewest = std::min(fewest, culled.near_count);
    }
    EXPECT_GT(touching, 1000) << "the sweep did contact work";
    EXPECT_LT(fewest, static_cast<int>(culled.objects.size())) << "the broad phase culled";
}

// One test per mode, so that CTest runs the three sweeps (the longest unit tests under ASan)
// side by side.
TEST(BroadPhase, SweepOverAGridInContactModeIsBitForBitTheSame) {
    expectSameAsEveryObject(Mode::Contact, grid(40, 25), 2000);
}

TEST(BroadPhase, SweepOverAGridInGraspModeIsBitForBitTheSame) {
    expectSameAsEveryObject(Mode::Grasp, grid(40, 25), 2000);
}

TEST(BroadPhase, SweepOverAGridInCoupledModeIsBitForBitTheSame) {
    expectSameAsEveryObject(Mode::Coupled, grid(40, 25), 2000);
}

// Two hands, the second a left one sweeping the grid 0.4 m beside the first: the candidates
// are the union of both hands' and the results those of the step without culling.
TEST(BroadPhase, TwoHandsSweepingAGridAreBitForBitTheSame) {
    Model model;
    model.hands[0] = HandGeometry::defaults(true);
    model.hands[1] = HandGeometry::defaults(true, Side::Left);
    model.hand_count = 2;
    model.params.mode = Mode::Coupled;
    CulledAndReference run(model, grid(40, 25));
    int touching = 0;
    int fewest = static_cast<int>(run.culled.objects.size());
    for (int i = 0; i < 2000; ++i) {
        std::array<TickInput, 2> inputs{handd::testing::gridSweep(i), handd::testing::gridSweep(i)};
        inputs[1].world_from_tracker.position.y += 0.4;
        step(model, run.culled, inputs, run.a);
        step(model, run.reference, inputs, run.b);
        ASSERT_EQ(difference(run.a, run.b), "") << "tick " << i;
        for (int s = 0; s < run.a.hands[1].sensor_count; ++s) {
            touching +=
                run.a.hands[1].sensors[static_cast<std::size_t>(s)].state != SensorState::Free;
        }
        fewest = std::min(fewest, run.culled.near_count);
    }
    EXPECT_GT(touching, 500) << "the second hand did contact work";
    EXPECT_LT(fewest, static_cast<int>(run.culled.objects.size())) << "the broad phase culled";
}

TEST(BroadPhase, EveryScenarioIsBitForBitTheSame) {
    for (const std::string_view name : sim::scenarioNames()) {
        handd::testing::ScenarioRunner culled(name);
        handd::testing::ScenarioRunner reference(name);
        reference.state.broad_phase = false;
        while (culled.time() < std::min(culled.scenario->duration(), 5.0)) {
            culled.tick();
            reference.tick();
            ASSERT_EQ(difference(culled.result, reference.result), "")
                << name << " at " << culled.time();
        }
    }
}

// A contact outlives its object's leaving the hand's reach (here the object is put 1 m away
// between ticks): the contact still pushes it, so a held object stays a candidate.
TEST(BroadPhase, AHeldObjectOutOfReachStaysACandidate) {
    Model model;
    model.hands[0] = HandGeometry::defaults();
    model.params.mode = Mode::Contact;
    Object slab;
    slab.shape.kind = ShapeKind::Box;
    slab.shape.half_extents = Vec3(0.2, 0.2, 0.018);
    slab.world_from_object.position = Vec3(0.0, 0.1, 0.014);
    for (const bool pad : {false, true}) {
        SCOPED_TRACE(pad ? "with the grid" : "small scene");
        CulledAndReference run(model, padded({slab}, pad));
        State& culled = run.culled;
        State& reference = run.reference;
        TickResult& a = run.a;
        TickResult& b = run.b;
        for (int i = 0; i < 40; ++i) {
            TickInput input;
            input.time_s = i * 1e-3;
            input.world_from_tracker.position = Vec3((i % 2) * 1e-4, 0.0, 0.0);
            if (i == 20) {
                ASSERT_NE(a.hands[0].sensors[0].state, SensorState::Free);
                // Moved between steps, so the grid is told (the step's own moves it follows).
                culled.objects[0].world_from_object.position.x += 1.0;
                reference.objects[0].world_from_object.position.x += 1.0;
                if (culled.grid.built()) {
                    culled.grid.update(0, culled.objects[0].world_from_object.position);
                    reference.grid.update(0, reference.objects[0].world_from_object.position);
                }
            }
            step(model, culled, input, a);
            step(model, reference, input, b);
            ASSERT_EQ(difference(a, b), "") << "tick " << i;
        }
        EXPECT_NE(a.objects[0].linear_increment, Vec3(0.0)) << "the far slab was still pushed";
        EXPECT_EQ(culled.grid.built(), pad);
    }
}

// A secure grasp carries its object with the wrist whatever lies between them (here it lies
// 1 m away, touched by no sensor): a carried object is a candidate.
TEST(BroadPhase, AnObjectInASecureGraspIsCarriedFromOutOfReach) {
    Model model;
    model.hands[0] = HandGeometry::defaults();
    model.params.mode = Mode::Coupled;
    Object ball;
    ball.world_from_object.position = Vec3(1.0, 0.0, 0.0);
    for (const bool pad : {false, true}) {
        SCOPED_TRACE(pad ? "with the grid" : "small scene");
        CulledAndReference run(model, padded({ball}, pad));
        State& culled = run.culled;
        State& reference = run.reference;
        TickResult& a = run.a;
        TickResult& b = run.b;
        for (int i = 0; i < 5; ++i) {
            TickInput input;
            input.time_s = i * 1e-3;
            input.world_from_tracker.position = Vec3(0.01 * i, 0.0, 0.0);
            step(model, culled, input, a);
            step(model, reference, input, b);
            ASSERT_EQ(difference(a, b), "") << "tick " << i;
            forceSecureGrasp(culled, 0);
            forceSecureGrasp(reference, 0);
        }
        EXPECT_NEAR(a.objects[0].world_from_object.position.x, 1.04, 1e-12) << "carried 4 cm";
    }
}

// The candidates: in index order, every object within reach, few of a large scene.
TEST(BroadPhase, CandidatesAreTheObjectsWithinReachInIndexOrder) {
    Model model;
    model.hands[0] = HandGeometry::defaults();
    State state = makeState(model, grid(100, 100));
    TickResult result = makeResult(state);
    step(model, state, TickInput{}, result);
    const double reach = handReach(model.hands[0]);
    // The default hand: the middle fingertip lies some 19 cm from the wrist.
    EXPECT_GT(reach, 0.17);
    EXPECT_LT(reach, 0.25);
    int within = 0;
    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        within += glm::length(state.objects[o].world_from_object.position) < reach;
    }
    ASSERT_GT(state.near_count, 0);
    EXPECT_GE(state.near_count, within);
    EXPECT_LT(state.near_count, 200) << "of 10,000";
    for (int i = 1; i < state.near_count; ++i) {
        EXPECT_LT(state.near[static_cast<std::size_t>(i - 1)],
                  state.near[static_cast<std::size_t>(i)]);
    }
}

// Every object is where the grid looks for it after each step: a ball carried a metre by a
// secure grasp (through ten cells) and the objects the sweep pushes.
TEST(BroadPhase, TheGridFollowsEveryObjectTheStepMoves) {
    const auto expectFound = [](const State& state, int tick) {
        for (std::size_t o = 0; o < state.objects.size(); ++o) {
            bool found = false;
            state.grid.visit(state.objects[o].world_from_object.position, 0.0,
                             [&](int i) { found = found || i == static_cast<int>(o); });
            ASSERT_TRUE(found) << "object " << o << " at tick " << tick;
        }
    };
    Model model;
    model.hands[0] = HandGeometry::defaults();
    model.params.mode = Mode::Coupled;
    Object ball;
    ball.world_from_object.position = Vec3(0.0, 0.05, 0.0);
    State state = makeState(model, padded({ball}, true));
    TickResult result = makeResult(state);
    for (int i = 0; i < 101; ++i) {
        TickInput input;
        input.time_s = i * 1e-3;
        input.world_from_tracker.position = Vec3(0.01 * i, 0.0, 0.0);
        step(model, state, input, result);
        expectFound(state, i);
        forceSecureGrasp(state, 0);
    }
    EXPECT_NEAR(state.objects[0].world_from_object.position.x, 1.0, 1e-9) << "carried 1 m";
    State swept = makeState(model, grid(40, 25));
    TickResult r = makeResult(swept);
    for (int i = 0; i < 2000; ++i) {
        step(model, swept, handd::testing::gridSweep(i), r);
        if (i % 100 == 0) {
            expectFound(swept, i);
        }
    }
}

// In a scene of 10,000 with one object under the hand, a tick looks at that one object: the
// broad phase finds it alone, the grasp update and the report visit it alone, and nothing
// changes once it lies still.
TEST(BroadPhase, ALargeSceneTickVisitsOnlyTheObjectsNearTheHand) {
    Model model;
    model.hands[0] = HandGeometry::defaults();
    model.params.kt = 0.0;
    model.params.kr = 0.0;
    Object slab;
    slab.id = 1;
    slab.shape.kind = ShapeKind::Box;
    slab.shape.half_extents = Vec3(0.2, 0.2, 0.018);
    slab.world_from_object.position = Vec3(0.0, 0.1, 0.014);
    std::vector<Object> scene{slab};
    for (Object o : grid(100, 100)) {
        o.id += 2;
        o.world_from_object.position += Vec3(0.45, -1.25, 0.0); // beyond the hand's reach
        if (scene.size() < 10000)
            scene.push_back(o);
    }
    State state = makeState(model, std::move(scene));
    TickResult result = makeResult(state);
    ASSERT_TRUE(state.grid.built());
    for (int i = 0; i < 20; ++i) {
        TickInput input;
        input.time_s = i * 1e-3;
        input.world_from_tracker.position = Vec3((i % 2) * 1e-4, 0.0, 0.0);
        step(model, state, input, result);
        if (i == 0) {
            EXPECT_EQ(result.changed_count, 10000) << "a result's first step reports every object";
            continue;
        }
        EXPECT_EQ(state.near_count, 1);
        EXPECT_EQ(state.near[0], 0);
        EXPECT_EQ(state.visit_count, 1);
        EXPECT_EQ(result.changed_count, 0) << "tick " << i;
        EXPECT_EQ(result.hands[0].sensors[0].state, SensorState::Contact);
    }
}

// One hand beside the 40 x 25 grid (1,000 objects, some 100 within its reach): how many
// candidates a step with `input` finds.
struct BesideTheGrid {
    Model model;
    State state;
    TickResult result;
    BesideTheGrid() {
        model.hands[0] = HandGeometry::defaults();
        state = makeState(model, grid(40, 25));
        result = makeResult(state);
    }
    int candidates(TickInput& input) {
        step(model, state, input, result);
        input.time_s += 1e-3;
        return state.near_count;
    }
};

// Not a unit rotation at the wrist: no reach can be trusted, every object is a candidate.
TEST(BroadPhase, AWristRotationThatIsNotUnitCullsNothing) {
    BesideTheGrid run;
    TickInput input;
    input.world_from_tracker.orientation = Quat(2.0, 0.0, 0.0, 0.0);
    EXPECT_EQ(run.candidates(input), 1000);
}

// A measured sensor centre that is not finite (a NaN joint angle: an infinite one is clamped to
// its limit): no reach can be trusted either, every object is a candidate; finite angles cull
// again.
TEST(BroadPhase, ANonFiniteSensorCentreCullsNothing) {
    BesideTheGrid run;
    TickInput input;
    input.measured[jointIndex(kRing, kFlex2)] = std::nan("");
    EXPECT_EQ(run.candidates(input), 1000);
    input.measured[jointIndex(kRing, kFlex2)] = 0.3;
    const int culled = run.candidates(input);
    EXPECT_LT(culled, 1000);
    EXPECT_GT(culled, 0);
}

} // namespace
} // namespace handd::model
