// The step's shortcuts give bit for bit what the plain computations they replace give.
// links: handd_sim
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "model/posture.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

using handd::testing::ScenarioRunner;

bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const Vec3& a, const Vec3& b) {
    return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(const Pose& a, const Pose& b) {
    return same(a.position, b.position) && same(a.orientation.w, b.orientation.w) &&
           same(a.orientation.x, b.orientation.x) && same(a.orientation.y, b.orientation.y) &&
           same(a.orientation.z, b.orientation.z);
}

JointAngles randomAngles(const HandGeometry& hand, std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    JointAngles a{};
    for (int f = 0; f < kFingers; ++f) {
        for (int j = 0; j < kJointsPerFinger; ++j) {
            const JointLimit l = hand.fingers[f].limits[j];
            a[jointIndex(f, j)] = l.lower + unit(rng) * (l.upper - l.lower);
        }
    }
    return a;
}

Pose randomPose(std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    return Pose{Vec3{unit(rng), unit(rng), unit(rng)},
                glm::normalize(Quat{unit(rng), unit(rng), unit(rng), unit(rng)})};
}

// Only joint kFlex0 + flex changed: the frames from there on, as the whole chain gives them.
TEST(StepShortcuts, FingerKinematicsAfterOneJointIsTheWholeChainBitwise) {
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> turn(-1.0, 1.0);
    for (Side side : {Side::Right, Side::Left}) {
        const HandGeometry hand = HandGeometry::defaults(false, side);
        for (int trial = 0; trial < 200; ++trial) {
            const Pose wrist = randomPose(rng);
            JointAngles a = randomAngles(hand, rng);
            for (int f = 0; f < kFingers; ++f) {
                for (int flex = 1; flex < kSegmentsPerFinger; ++flex) {
                    std::array<Pose, kSegmentsPerFinger + 1> frames;
                    fingerKinematics(hand, wrist, a, f, frames);
                    a[jointIndex(f, kFlex0 + flex)] += turn(rng);
                    fingerKinematicsAfter(hand, a, f, flex, frames);
                    std::array<Pose, kSegmentsPerFinger + 1> whole;
                    fingerKinematics(hand, wrist, a, f, whole);
                    for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                        ASSERT_TRUE(same(frames[k], whole[k]))
                            << "finger " << f << " flex " << flex << " frame " << k;
                    }
                }
            }
        }
    }
}

// A finger's chain from its FingerRoot, through changes of every joint (the abduction's
// among them, and back), is the plain chain bit for bit; so is the root's base frame.
TEST(StepShortcuts, FingerRootChainIsThePlainChainBitwise) {
    std::mt19937 rng(17u);
    std::uniform_int_distribution<int> joint(0, kJointsPerFinger - 1);
    std::uniform_real_distribution<double> turn(-0.5, 0.5);
    for (Side side : {Side::Right, Side::Left}) {
        const HandGeometry hand = HandGeometry::defaults(false, side);
        for (int trial = 0; trial < 100; ++trial) {
            const Pose wrist = randomPose(rng);
            JointAngles a = randomAngles(hand, rng);
            JointTurnCache turns;
            for (int f = 0; f < kFingers; ++f) {
                FingerRoot root(hand, wrist, f);
                ASSERT_TRUE(same(root.worldFromBase(), wrist * hand.fingers[f].wrist_from_base));
                const double first_abduction = a[jointIndex(f, kAbduction)];
                for (int change = 0; change < 12; ++change) {
                    const int j = jointIndex(f, joint(rng));
                    // Now and then the abduction goes back to an angle the root had before.
                    a[j] = change % 5 == 4 && j == jointIndex(f, kAbduction) ? first_abduction
                                                                             : a[j] + turn(rng);
                    std::array<Pose, kSegmentsPerFinger + 1> frames;
                    fingerKinematics(hand, root, a, f, frames, turns);
                    std::array<Pose, kSegmentsPerFinger + 1> plain;
                    fingerKinematics(hand, wrist, a, f, plain);
                    for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                        ASSERT_TRUE(same(frames[k], plain[k]))
                            << "finger " << f << " change " << change << " frame " << k;
                    }
                }
            }
        }
    }
}

// A query with the inverse pose taken once (InverseMemo, as the posture pass keeps it) is the
// plain query bit for bit, however the memo's objects alternate.
TEST(StepShortcuts, QueriesWithAKeptInversePoseArePlainQueriesBitwise) {
    std::mt19937 rng(19u);
    std::uniform_real_distribution<double> unit(-0.1, 0.1);
    std::vector<Object> objects(3);
    for (std::size_t i = 0; i < objects.size(); ++i) {
        objects[i].shape.kind = static_cast<ShapeKind>(i);
        objects[i].shape.radius = 0.03;
        objects[i].shape.half_height = 0.04;
        objects[i].shape.half_extents = Vec3{0.02, 0.03, 0.05};
        objects[i].world_from_object = randomPose(rng);
    }
    InverseMemo memo;
    for (int q = 0; q < 3000; ++q) {
        const Object& object = objects[static_cast<std::size_t>(q % 7 % 3)];
        const Vec3 p = object.world_from_object.position + Vec3{unit(rng), unit(rng), unit(rng)};
        const Pose& inverse = memo.of(object);
        ASSERT_TRUE(same(inverse, object.world_from_object.inverse()));
        const SurfaceQuery kept = query(object, inverse, p);
        const SurfaceQuery plain = query(object, p);
        ASSERT_TRUE(same(kept.distance, plain.distance)) << q;
        ASSERT_TRUE(same(kept.closest, plain.closest)) << q;
        ASSERT_TRUE(same(kept.normal, plain.normal)) << q;
        ASSERT_TRUE(
            same(signedDistanceLocal(object.shape, inverse.apply(p)), signedDistance(object, p)))
            << q;
    }
}

// The distance alone is queryLocal()'s distance, inside, outside, on faces, edges and axes.
TEST(StepShortcuts, SignedDistanceLocalIsTheQuerysDistanceBitwise) {
    std::mt19937 rng(11u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<Shape> shapes(3);
    shapes[0].kind = ShapeKind::Sphere;
    shapes[1].kind = ShapeKind::Cylinder;
    shapes[1].radius = 0.03;
    shapes[1].half_height = 0.05;
    shapes[2].kind = ShapeKind::Box;
    shapes[2].half_extents = Vec3{0.02, 0.04, 0.03};
    // Exact coordinates on the surfaces and axes, besides random ones, exercise every branch.
    const std::array<double, 9> grid{-0.05, -0.04, -0.03, -0.02, 0.0, 0.02, 0.03, 0.04, 0.05};
    for (const Shape& shape : shapes) {
        int inside = 0;
        for (double x : grid) {
            for (double y : grid) {
                for (double z : grid) {
                    const Vec3 p{x, y, z};
                    ASSERT_TRUE(same(signedDistanceLocal(shape, p), queryLocal(shape, p).distance))
                        << static_cast<int>(shape.kind) << " at " << x << " " << y << " " << z;
                }
            }
        }
        for (int i = 0; i < 20000; ++i) {
            const Vec3 p = 0.08 * Vec3{unit(rng), unit(rng), unit(rng)};
            const double d = signedDistanceLocal(shape, p);
            ASSERT_TRUE(same(d, queryLocal(shape, p).distance)) << static_cast<int>(shape.kind);
            inside += d < 0.0;
        }
        EXPECT_GT(inside, 500) << "the sample reaches inside the shape";
    }
}

// The corrected posture's kinematics and penetrations from the correction are those that
// forwardKinematics() and penetrationIn() give for the corrected angles: in scenes of one object
// and of two (the pass's depths leave out the objects a fix cleared, never the others).
TEST(StepShortcuts, CorrectedPoseAndDepthsAreTheKinematicsOfTheCorrectedAnglesBitwise) {
    std::mt19937 rng(13u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const HandGeometry hand = HandGeometry::defaults(true);
    int corrected_fingers = 0;
    int deep = 0;
    const auto randomObject = [&](int kind) {
        Object o;
        o.shape.kind = static_cast<ShapeKind>(kind);
        o.shape.radius = 0.01 + 0.03 * unit(rng);
        o.shape.half_extents = Vec3{0.02 + 0.03 * unit(rng), 0.02 + 0.03 * unit(rng), 0.02};
        o.world_from_object =
            Pose{Vec3{-0.04 + 0.1 * unit(rng), 0.08 + 0.1 * unit(rng), -0.01 + 0.08 * unit(rng)},
                 glm::normalize(Quat{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, 0.3})};
        return o;
    };
    for (int trial = 0; trial < 400; ++trial) {
        const Pose wrist = Pose{Vec3{0.01 * unit(rng), 0.0, 0.0}, Quat{1.0, 0.0, 0.0, 0.0}};
        const JointAngles measured = randomAngles(hand, rng);
        std::vector<Object> objects{randomObject(trial % 3)};
        if (trial % 4 == 3) {
            objects.push_back(randomObject((trial / 4) % 3));
        }
        const SceneView scene{objects, {}, {}, false};
        HandPose measured_pose;
        forwardKinematics(hand, wrist, measured, measured_pose);
        std::array<PostureTarget, kMaxSensors> targets{};
        for (int s = 0; s < hand.sensor_count; ++s) {
            const Vec3 p = measured_pose.sensor_centre[s];
            double phi = 0.0;
            const int o = deepestPenetratedIn(scene, p, hand.sensors[s].radius, phi);
            if (o >= 0) {
                const SurfaceQuery q = query(objects[static_cast<std::size_t>(o)], p);
                targets[s] =
                    PostureTarget{SensorState::Correction, o, q.closest + 0.008 * q.normal};
            }
        }
        const std::span<const PostureTarget> span(targets.data(), hand.sensor_count);
        JointAngles plain;
        PostureOutcome plain_outcome;
        correctPostureIn(hand, wrist, measured, scene, span, 1e-5, plain, plain_outcome);
        JointAngles corrected;
        HandPose pose;
        PostureOutcome outcome;
        correctPostureFrom(hand, measured_pose, measured, scene, span, 1e-5, corrected, pose,
                           outcome);
        HandPose reference;
        forwardKinematics(hand, wrist, corrected, reference);
        for (int j = 0; j < kJoints; ++j) {
            ASSERT_TRUE(same(corrected[j], plain[j])) << "trial " << trial << " joint " << j;
        }
        // Started from the measured posture's turns and depths (what the step hands it): the
        // same angles, frames and outcome.
        JointTurnCache turns;
        FingerRoots roots;
        HandPose cached_pose;
        forwardKinematics(hand, wrist, measured, cached_pose, turns, roots);
        std::array<double, kMaxSensors> depths{};
        for (int s = 0; s < hand.sensor_count; ++s) {
            depths[s] =
                penetrationIn(scene, measured_pose.sensor_centre[s], hand.sensors[s].radius);
        }
        JointAngles seeded;
        HandPose seeded_pose;
        PostureOutcome seeded_outcome;
        correctPostureFrom(hand, measured_pose, measured, scene, span, 1e-5, seeded, seeded_pose,
                           seeded_outcome, &turns, &roots,
                           std::span<const double>(depths.data(), hand.sensor_count));
        for (int j = 0; j < kJoints; ++j) {
            ASSERT_TRUE(same(seeded[j], plain[j])) << "trial " << trial << " joint " << j;
        }
        for (int f = 0; f < kFingers; ++f) {
            for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                ASSERT_TRUE(same(seeded_pose.bone[f][k], reference.bone[f][k]))
                    << "trial " << trial << " finger " << f << " frame " << k;
            }
        }
        for (int s = 0; s < hand.sensor_count; ++s) {
            ASSERT_EQ(seeded_outcome.limit_reached[s], plain_outcome.limit_reached[s]) << s;
            ASSERT_EQ(seeded_outcome.penetration_known[s], outcome.penetration_known[s]) << s;
            ASSERT_TRUE(same(seeded_outcome.penetration[s], outcome.penetration[s]))
                << "trial " << trial << " " << s;
        }
        corrected_fingers += corrected != measured;
        ASSERT_TRUE(same(pose.world_from_wrist, reference.world_from_wrist));
        for (int f = 0; f < kFingers; ++f) {
            for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                ASSERT_TRUE(same(pose.bone[f][k], reference.bone[f][k]))
                    << "trial " << trial << " finger " << f << " frame " << k;
            }
        }
        for (int s = 0; s < hand.sensor_count; ++s) {
            ASSERT_TRUE(same(pose.sensor_centre[s], reference.sensor_centre[s])) << s;
            EXPECT_EQ(outcome.limit_reached[s], plain_outcome.limit_reached[s]) << s;
            if (outcome.penetration_known[s]) {
                const double depth =
                    penetrationIn(scene, reference.sensor_centre[s], hand.sensors[s].radius);
                ASSERT_TRUE(same(outcome.penetration[s], depth)) << "trial " << trial << " " << s;
                deep += depth > 0.0;
            }
        }
    }
    EXPECT_GT(corrected_fingers, 100); // the sample really exercises the correction
    EXPECT_GT(deep, 10);               // and depths the correction could not clear
}

// The step's frame: the corrected pose is the corrected angles' kinematics, and each
// residual penetration that of its displayed centre, through a scenario's contacts.
TEST(StepShortcuts, StepsCorrectedPoseAndResidualsAreThePlainOnesBitwise) {
    for (const char* name : {"roll-sphere", "orient-cylinder", "press-two-boxes"}) {
        ScenarioRunner run(name, Mode::Coupled);
        int touching = 0;
        while (run.time() < 4.0) {
            run.tick();
            const TickResult& r = run.result;
            HandPose reference;
            forwardKinematics(run.model.hands[0], r.hands[0].measured_pose.world_from_wrist,
                              r.hands[0].corrected_angles, reference);
            const SceneView scene{run.state.objects, {}, {}, false};
            for (int s = 0; s < r.hands[0].sensor_count; ++s) {
                ASSERT_TRUE(
                    same(r.hands[0].corrected_pose.sensor_centre[s], reference.sensor_centre[s]));
                const double depth = penetrationIn(scene, r.hands[0].sensors[s].displayed_centre,
                                                   run.model.hands[0].sensors[s].radius);
                ASSERT_TRUE(same(r.hands[0].sensors[s].residual_penetration, depth))
                    << name << " t=" << run.time() << " sensor " << s;
                touching += r.hands[0].sensors[s].state != SensorState::Free;
            }
            for (int f = 0; f < kFingers; ++f) {
                for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                    ASSERT_TRUE(same(r.hands[0].corrected_pose.bone[f][k], reference.bone[f][k]));
                }
            }
        }
        EXPECT_GT(touching, 1000) << name;
    }
}

// The posture correction takes the automaton's depths at the measured centres only while the
// objects stand where the automaton saw them: a slab held still (kt = kr = 0, as the
// benchmark's contact15) and the same slab pushed by the fingers, the glove moving.
TEST(StepShortcuts, ResidualsWithAStillOrAMovedObjectAreThePlainOnesBitwise) {
    for (const double gain : {0.0, 1.0}) {
        Model model;
        model.hands[0] = HandGeometry::defaults();
        model.params.mode = Mode::Contact;
        model.params.kt = model.params.kr = gain;
        Object slab;
        slab.id = 1;
        slab.shape.kind = ShapeKind::Box;
        slab.shape.half_extents = Vec3(0.2, 0.2, 0.018);
        slab.world_from_object.position = Vec3(0.0, 0.1, 0.014);
        State state = makeState(model, {slab});
        TickResult result = makeResult(state);
        std::mt19937 rng(29u);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        TickInput input;
        int inside = 0;
        int moved = 0;
        for (int tick = 0; tick < 300; ++tick) {
            input.time_s = 1e-3 * tick;
            input.world_from_tracker.position = Vec3((tick & 1) * 1e-4, 0.0, 0.0);
            if (tick % 4 == 0) { // a glove sample held over four ticks
                for (double& a : input.measured) {
                    a = 0.3 * unit(rng) - 0.1;
                }
            }
            const Pose before = state.objects[0].world_from_object;
            step(model, state, std::span<const TickInput>(&input, 1), result);
            moved += !same(before, state.objects[0].world_from_object);
            const SceneView scene{state.objects, {}, {}, false};
            const HandResult& hand = result.hands[0];
            for (int s = 0; s < hand.sensor_count; ++s) {
                const double depth = penetrationIn(scene, hand.sensors[s].displayed_centre,
                                                   model.hands[0].sensors[s].radius);
                ASSERT_TRUE(same(hand.sensors[s].residual_penetration, depth))
                    << "gain " << gain << " tick " << tick << " sensor " << s;
                inside += depth > 0.0;
            }
        }
        EXPECT_GT(inside, 100) << gain; // sensors the correction leaves inside
        if (gain == 0.0) {
            EXPECT_EQ(moved, 0);
        } else {
            EXPECT_GT(moved, 100);
        }
    }
}

// The cached turns are the fresh ones, and the roots the chains leave are FingerRoot's own
// products: repeated angles, both zeros, a NaN, both hands.
TEST(StepShortcuts, JointTurnCacheGivesTheFreshKinematicsBitwise) {
    std::mt19937 rng(17u);
    for (Side side : {Side::Right, Side::Left}) {
        const HandGeometry hand = HandGeometry::defaults(true, side);
        JointTurnCache cache;
        JointAngles a = randomAngles(hand, rng);
        int reused = 0;
        for (int trial = 0; trial < 400; ++trial) {
            const int j = trial % kJoints;
            switch (trial % 5) {
            case 0:
                a = randomAngles(hand, rng);
                break;
            case 1:
                a[j] = 0.0;
                break;
            case 2:
                a[(trial - 1) % kJoints] = -0.0; // the joint the last trial set to +0
                break;
            case 3:
                a[j] = trial % 7 == 0 ? std::nan("") : a[j];
                break;
            default:
                ++reused; // the same angles again
            }
            const Pose wrist = randomPose(rng);
            HandPose cached;
            HandPose plain;
            FingerRoots roots;
            forwardKinematics(hand, wrist, a, cached, cache, roots);
            forwardKinematics(hand, wrist, a, plain);
            for (int f = 0; f < kFingers; ++f) {
                // The kept root's frames (its abducted one kept, not taken again) against a fresh
                // root's products.
                FingerRoot fresh(hand, wrist, f);
                FingerRoot kept = roots[static_cast<std::size_t>(f)];
                JointTurnCache turns;
                const Pose kept_abducted = kept.abducted(hand, f, &a[jointIndex(f, 0)], turns);
                ASSERT_TRUE(same(kept.worldFromBase(), fresh.worldFromBase())) << trial;
                ASSERT_TRUE(
                    same(kept_abducted, fresh.abducted(hand, f, &a[jointIndex(f, 0)], turns)) ||
                    std::isnan(a[jointIndex(f, 0)]))
                    << "trial " << trial << " finger " << f;
                for (int k = 0; k <= kSegmentsPerFinger; ++k) {
                    ASSERT_TRUE(same(cached.bone[f][k], plain.bone[f][k]) ||
                                std::isnan(a[jointIndex(f, 0)]) ||
                                std::isnan(a[jointIndex(f, 1)]) ||
                                std::isnan(a[jointIndex(f, 2)]) || std::isnan(a[jointIndex(f, 3)]))
                        << "trial " << trial << " finger " << f << " frame " << k;
                }
            }
        }
        EXPECT_GT(reused, 50);
    }
    // The sine of half of -0 is -0: a cache that took -0 for +0 would give +0.
    JointTurnCache cache;
    EXPECT_FALSE(std::signbit(cache(3, 0.0).s));
    EXPECT_TRUE(std::signbit(cache(3, -0.0).s));
    EXPECT_TRUE(same(cache(3, 0.25).s, std::sin(0.125)));
    EXPECT_TRUE(same(cache(3, 0.25).c, std::cos(0.125)));
}

void expectSameSensor(const SensorResult& a, const SensorResult& b, const std::string& where) {
    EXPECT_EQ(a.state, b.state) << where;
    EXPECT_EQ(a.transition, b.transition) << where;
    EXPECT_EQ(a.object, b.object) << where;
    EXPECT_EQ(a.object_id, b.object_id) << where;
    EXPECT_TRUE(same(a.measured_centre, b.measured_centre)) << where;
    EXPECT_TRUE(same(a.corrected_centre, b.corrected_centre)) << where;
    EXPECT_TRUE(same(a.displayed_centre, b.displayed_centre)) << where;
    EXPECT_TRUE(same(a.normal, b.normal)) << where;
    EXPECT_TRUE(same(a.profile.fc, b.profile.fc) && same(a.profile.fn, b.profile.fn) &&
                same(a.profile.ft, b.profile.ft) && same(a.profile.ft_norm, b.profile.ft_norm) &&
                same(a.profile.ft_reference_norm, b.profile.ft_reference_norm) &&
                same(a.profile.fc_reference, b.profile.fc_reference) &&
                same(a.profile.mu, b.profile.mu))
        << where;
    EXPECT_TRUE(same(a.displacement, b.displacement)) << where;
    EXPECT_TRUE(same(a.residual_penetration, b.residual_penetration)) << where;
    EXPECT_EQ(a.limit_reached, b.limit_reached) << where;
    EXPECT_EQ(a.also_count, b.also_count) << where;
    // Every further contact, used or not: the unused ones as constructed.
    for (std::size_t j = 0; j < a.also.size(); ++j) {
        const ContactResult& x = a.also[j];
        const ContactResult& y = b.also[j];
        EXPECT_TRUE(x.state == y.state && x.transition == y.transition && x.object == y.object &&
                    x.object_id == y.object_id && same(x.corrected_centre, y.corrected_centre) &&
                    same(x.normal, y.normal) && same(x.profile.fc, y.profile.fc) &&
                    same(x.profile.mu, y.profile.mu) && same(x.displacement, y.displacement))
            << where << " also " << j;
    }
}

// A result reused tick after tick (each sensor's reset in place) is the result a fresh one
// gets, including the further contacts a sensor had and lost.
TEST(StepShortcuts, AReusedResultIsAFreshOneBitwise) {
    ScenarioRunner run("press-two-boxes", Mode::Contact);
    ScenarioRunner fresh("press-two-boxes", Mode::Contact);
    int several = 0;
    int lost = 0;
    int before = 0;
    while (run.time() < 6.0) {
        run.tick();
        fresh.result = makeResult(fresh.state);
        fresh.tick();
        int also = 0;
        for (int s = 0; s < run.result.hands[0].sensor_count; ++s) {
            expectSameSensor(run.result.hands[0].sensors[s], fresh.result.hands[0].sensors[s],
                             "t=" + std::to_string(run.time()) + " sensor " + std::to_string(s));
            also += run.result.hands[0].sensors[s].also_count;
        }
        several += also > 0;
        lost += also < before;
        before = also;
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
    EXPECT_GT(several, 100) << "sensors touched both boxes";
    EXPECT_GT(lost, 0) << "and let one go";
}

} // namespace
} // namespace handd::model
