// Model results on the wire: every Frame field from its TickResult, the Welcome, the scene
// change event, conversions.
// links: handd_messages handd_sim
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "messages/scene_event.hpp"
#include "tests/unit/harness/counting_allocator.hpp"
#include "tests/unit/harness/scenario_runner.hpp"
#include "wire/framing.hpp"

namespace handd::messages {
namespace {

using handd::testing::g_allocations;
using handd::testing::ScenarioRunner;

void expectVec(const v1::Vec3& wire, const model::Vec3& v) {
    EXPECT_EQ(wire.x(), v.x);
    EXPECT_EQ(wire.y(), v.y);
    EXPECT_EQ(wire.z(), v.z);
}

// A frame from the middle of the roll, where tips are in CONTACT and the sphere turns.
class FrameTest : public ::testing::Test {
protected:
    FrameTest()
        : run("roll-sphere", model::Mode::Contact) {
        run.runUntil(1.5);
        FrameTiming timing;
        timing.seq = 77;
        timing.tick_monotonic_ns = 5'000'000'000;
        timing.tick_wall_ns = 1'700'000'000'000'000'000;
        timing.glove_sample_ns = 4'990'000'000;
        timing.tracker_sample_ns = -1;
        buildFrame(run.model, run.result, timing, frame);
    }
    ScenarioRunner run;
    v1::Frame frame;
};

TEST_F(FrameTest, TimingAndSampleAges) {
    EXPECT_EQ(frame.seq(), 77u);
    EXPECT_EQ(frame.tick(), run.result.tick);
    EXPECT_EQ(frame.time_s(), run.result.time_s);
    EXPECT_EQ(frame.tick_monotonic_ns(), 5'000'000'000);
    EXPECT_TRUE(frame.glove().valid());
    EXPECT_EQ(frame.glove().age_ns(), 10'000'000);
    EXPECT_FALSE(frame.tracker().valid());
}

TEST_F(FrameTest, EverySensorCarriesItsStateAndProfile) {
    ASSERT_EQ(frame.sensors_size(), 15);
    int contact = 0;
    for (int i = 0; i < 15; ++i) {
        const model::SensorResult& s = run.result.hands[0].sensors[static_cast<std::size_t>(i)];
        const v1::SensorFrame& w = frame.sensors(i);
        EXPECT_EQ(w.index(), i);
        EXPECT_EQ(w.state(), toProto(s.state));
        EXPECT_EQ(w.transition(), toProto(s.transition));
        EXPECT_EQ(w.object_id(), s.object_id);
        expectVec(w.measured_centre(), s.measured_centre);
        expectVec(w.corrected_centre(), s.corrected_centre);
        expectVec(w.displayed_centre(), s.displayed_centre);
        expectVec(w.normal(), s.normal);
        expectVec(w.ft(), s.profile.ft);
        EXPECT_EQ(w.fc(), s.profile.fc);
        EXPECT_EQ(w.fn(), s.profile.fn);
        EXPECT_EQ(w.ft_norm(), s.profile.ft_norm);
        EXPECT_EQ(w.residual_penetration(), s.residual_penetration);
        EXPECT_EQ(w.limit_reached(), s.limit_reached);
        EXPECT_EQ(w.ft_reference_norm(), s.profile.ft_reference_norm);
        EXPECT_EQ(w.also_size(), s.also_count);
        if (std::isinf(s.profile.mu)) {
            EXPECT_TRUE(std::isinf(w.mu()));
        } else {
            EXPECT_EQ(w.mu(), s.profile.mu);
        }
        contact += w.state() == v1::SENSOR_STATE_CONTACT;
    }
    EXPECT_EQ(contact, 2); // thumb and index tips
    EXPECT_EQ(frame.sensors(5).state(), v1::SENSOR_STATE_CONTACT);
    EXPECT_EQ(frame.sensors(5).transition(), v1::TRANSITION_F);
}

TEST_F(FrameTest, ObjectsAndHands) {
    ASSERT_EQ(frame.objects_size(), 1);
    const model::ObjectResult& o = run.result.objects[0];
    EXPECT_EQ(frame.objects(0).id(), o.id);
    expectVec(frame.objects(0).world_from_object().position(), o.world_from_object.position);
    EXPECT_EQ(frame.objects(0).world_from_object().orientation().w(),
              o.world_from_object.orientation.w);
    expectVec(frame.objects(0).angular_increment(), o.angular_increment);
    EXPECT_GT(std::abs(frame.objects(0).angular_increment().x()) +
                  std::abs(frame.objects(0).angular_increment().y()) +
                  std::abs(frame.objects(0).angular_increment().z()),
              0.0); // the sphere is turning in this frame
    ASSERT_EQ(frame.measured().joint_angles_size(), model::kJoints);
    ASSERT_EQ(frame.corrected().joint_angles_size(), model::kJoints);
    for (int j = 0; j < model::kJoints; ++j) {
        EXPECT_EQ(frame.measured().joint_angles(j), run.result.hands[0].measured_angles[j]);
        EXPECT_EQ(frame.corrected().joint_angles(j), run.result.hands[0].corrected_angles[j]);
    }
    ASSERT_EQ(frame.corrected().bones_size(), 20);
    // Bone 4 * f + k is finger f's frame k (k = 3: the tip).
    expectVec(frame.corrected().bones(4 * model::kIndex + 3).position(),
              run.result.hands[0].corrected_pose.bone[model::kIndex][3].position);
}

TEST_F(FrameTest, OpenXrJointsFollowTheCorrectedHand) {
    ASSERT_EQ(frame.openxr_joints_size(), 26);
    // XR_HAND_JOINT_INDEX_TIP_EXT = 10, THUMB_TIP = 5, LITTLE_TIP = 25, WRIST = 1.
    expectVec(frame.openxr_joints(10).pose().position(),
              run.result.hands[0].corrected_pose.bone[model::kIndex][3].position);
    expectVec(frame.openxr_joints(5).pose().position(),
              run.result.hands[0].corrected_pose.bone[model::kThumb][3].position);
    expectVec(frame.openxr_joints(25).pose().position(),
              run.result.hands[0].corrected_pose.bone[model::kLittle][3].position);
    expectVec(frame.openxr_joints(1).pose().position(),
              run.result.hands[0].corrected_pose.world_from_wrist.position);
    // -Z of a joint points distal: from the index distal joint (9) towards its tip (10).
    const auto& distal = frame.openxr_joints(9).pose();
    const model::Quat q(distal.orientation().w(), distal.orientation().x(),
                        distal.orientation().y(), distal.orientation().z());
    const model::Vec3 along = run.result.hands[0].corrected_pose.bone[model::kIndex][3].position -
                              run.result.hands[0].corrected_pose.bone[model::kIndex][2].position;
    EXPECT_GT(glm::dot(q * model::Vec3(0, 0, -1), glm::normalize(along)), 0.999);
    for (int j = 0; j < 26; ++j) {
        EXPECT_GT(frame.openxr_joints(j).radius(), 0.0);
    }
}

TEST_F(FrameTest, ReusedFrameIsRewrittenNotAppended) {
    run.tick();
    buildFrame(run.model, run.result, FrameTiming{}, frame);
    EXPECT_EQ(frame.sensors_size(), 15);
    EXPECT_EQ(frame.objects_size(), 1);
    EXPECT_EQ(frame.openxr_joints_size(), 26);
    EXPECT_EQ(frame.measured().joint_angles_size(), model::kJoints);
}

TEST(Welcome, CarriesHandSceneAndClock) {
    ScenarioRunner run("orient-cylinder");
    WelcomeInfo info{"9.8.7", 500.0, 123, 456, {}};
    const v1::Welcome w = buildWelcome(run.model, run.state.objects, info);
    EXPECT_EQ(w.protocol_major(), kProtocolMajor);
    EXPECT_EQ(w.daemon_version(), "9.8.7");
    EXPECT_EQ(w.tick_rate_hz(), 500.0);
    EXPECT_EQ(w.clock().monotonic_ns(), 123);
    EXPECT_EQ(w.clock().wall_ns(), 456);
    ASSERT_EQ(w.hand().sensors_size(), 15);
    EXPECT_EQ(w.hand().sensors(0).radius(), 0.008);
    ASSERT_EQ(w.hand().fingers_size(), 5);
    ASSERT_EQ(w.scene().objects_size(), 1);
    EXPECT_EQ(w.scene().objects(0).shape().kind(), v1::SHAPE_KIND_CYLINDER);
    EXPECT_EQ(w.scene().objects(0).shape().radius(), run.state.objects[0].shape.radius);
    EXPECT_EQ(w.params().mode(), v1::MODE_COUPLED);
}

// The delimited ServerMessage that encodeSceneChanged() writes, read back: its event.
v1::Event readEvent(const std::string& bytes) {
    std::uint64_t length = 0;
    const int n = wire::decodeVarint(bytes, length);
    EXPECT_GT(n, 0);
    EXPECT_EQ(length + static_cast<std::uint64_t>(n), bytes.size()) << "one whole message";
    v1::ServerMessage m;
    EXPECT_TRUE(m.ParseFromArray(bytes.data() + n, static_cast<int>(length)));
    EXPECT_TRUE(m.has_event());
    return m.event();
}

// What protobuf writes for the same event, built as a message: the bytes to match.
std::string protobufSceneChanged(std::span<const model::Object> objects, std::uint64_t first_seq,
                                 std::int64_t monotonic_ns) {
    v1::ServerMessage m;
    m.mutable_event()->set_monotonic_ns(monotonic_ns);
    auto& changed = *m.mutable_event()->mutable_scene_changed();
    toProto(objects, *changed.mutable_scene());
    changed.set_first_seq(first_seq);
    return *wire::encodeDelimited(m);
}

// The event of a new scene carries it exactly as a Welcome does, and the first frame of it.
TEST(SceneChanged, CarriesTheSceneAsTheWelcomeDoesAndItsFirstFrame) {
    ScenarioRunner run("press-two-boxes");
    std::vector<model::Object> objects = run.state.objects;
    ASSERT_EQ(objects.size(), 2u);
    objects[1].id = 42;
    objects[1].mu_max = 0.7;
    objects[1].world_from_object.position = model::Vec3(0.1, -0.2, 0.3);
    const wire::SharedBytes bytes = encodeSceneChanged(*encodeScene(objects), 1234, 987'654'321);
    const v1::Event e = readEvent(*bytes);
    EXPECT_EQ(e.monotonic_ns(), 987'654'321);
    ASSERT_TRUE(e.has_scene_changed());
    EXPECT_EQ(e.scene_changed().first_seq(), 1234u);
    const v1::Scene& scene = e.scene_changed().scene();
    ASSERT_EQ(scene.objects_size(), 2);
    EXPECT_EQ(scene.objects(0).id(), objects[0].id);
    EXPECT_EQ(scene.objects(1).id(), 42);
    EXPECT_EQ(scene.objects(1).shape().kind(), v1::SHAPE_KIND_BOX);
    expectVec(scene.objects(1).shape().half_extents(), objects[1].shape.half_extents);
    expectVec(scene.objects(1).world_from_object().position(), model::Vec3(0.1, -0.2, 0.3));
    EXPECT_EQ(scene.objects(1).mu_max(), 0.7);
    const v1::Welcome w = buildWelcome(run.model, objects, WelcomeInfo{});
    EXPECT_EQ(scene.SerializeAsString(), w.scene().SerializeAsString());
    // An empty scene is a change too: the event says so with no objects.
    const v1::Event none = readEvent(*encodeSceneChanged(*encodeScene({}), 5, 0));
    EXPECT_TRUE(none.has_scene_changed());
    EXPECT_EQ(none.scene_changed().first_seq(), 5u);
    EXPECT_EQ(none.scene_changed().scene().objects_size(), 0);
    EXPECT_GE(kProtocolMinor, 5u) << "scene_changed is minor 5";
}

// Written by hand around bytes made beforehand, the event is what protobuf writes for it, byte
// for byte: for the values proto3 leaves out (0), a negative clock (ten bytes), seqs whose
// varints take one to ten bytes, and scenes whose lengths cross varint widths (the largest
// scene's 2 MiB among them).
TEST(SceneChanged, IsWhatProtobufWritesByteForByte) {
    ScenarioRunner run("press-two-boxes");
    const model::Object like = run.state.objects[1];
    for (const int count : {0, 1, 2, 127, 1000, 16384}) {
        std::vector<model::Object> objects(static_cast<std::size_t>(count), like);
        for (int i = 0; i < count; ++i) {
            auto& o = objects[static_cast<std::size_t>(i)];
            o.id = i * 37 - 500;
            o.world_from_object.position = model::Vec3(0.001 * i, -0.5, 0.25 * (i % 7));
            o.shape.kind = static_cast<model::ShapeKind>(i % 3);
        }
        const wire::SharedBytes scene = encodeScene(objects);
        for (const std::uint64_t seq : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{300},
                                        std::uint64_t{1} << 35, ~std::uint64_t{0}}) {
            for (const std::int64_t ns :
                 {std::int64_t{0}, std::int64_t{-1}, std::int64_t{1'700'000'000'000'000'000}}) {
                const std::string ours = *encodeSceneChanged(*scene, seq, ns);
                const std::string theirs = protobufSceneChanged(objects, seq, ns);
                // Not EXPECT_EQ: a failure would print both, megabytes each.
                const auto differ =
                    std::mismatch(ours.begin(), ours.end(), theirs.begin(), theirs.end());
                EXPECT_TRUE(ours == theirs)
                    << count << " objects, seq " << seq << ", ns " << ns << ": " << ours.size()
                    << " bytes against " << theirs.size() << ", the first difference at byte "
                    << (differ.first - ours.begin());
            }
        }
    }
}

// The same objects' result, m of them, with values of their own by `salt`.
void manyObjects(model::TickResult& result, int m, double salt) {
    result.objects.resize(static_cast<std::size_t>(m));
    result.changed_objects.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) {
        model::ObjectResult& o = result.objects[static_cast<std::size_t>(i)];
        o.id = i + 1;
        o.world_from_object.position = model::Vec3(salt + i, -salt, 0.5 * i);
        o.linear_increment = model::Vec3(salt * 1e-3, 0.0, i * 1e-6);
        o.angular_increment = model::Vec3(0.0, salt * 1e-4, 0.0);
        o.grasp = i % 5 == 0 ? model::GraspState::Grasping : model::GraspState::FreeHand;
        o.hand = o.grasp == model::GraspState::FreeHand ? -1 : 0;
        result.changed_objects[static_cast<std::size_t>(i)] = i;
    }
    result.changed_count = m;
}

// A frame of every object, then one of the few that changed, then every object again (a scene
// change, the short frames after it, the next change): the objects the short frame dropped go
// back whole into the next long one, which allocates nothing and is what a new frame would be,
// every field its own (none left from what the object was before).
TEST(Frame, ObjectsAFrameDropsGoWholeIntoTheNextThatGrows) {
    ScenarioRunner run("press-two-boxes");
    model::TickResult result = run.result;
    FrameTiming timing;
    v1::Frame frame;
    manyObjects(result, 1000, 1.0);
    timing.seq = 1;
    const long first = g_allocations.load();
    buildFrame(run.model, result, timing, frame);
    EXPECT_GT(g_allocations.load() - first, 1000) << "the first, into a new frame, does";
    ASSERT_EQ(frame.objects_size(), 1000);
    result.changed_count = 1;
    result.changed_objects[0] = 7;
    timing.seq = 2;
    buildFrame(run.model, result, timing, frame);
    ASSERT_EQ(frame.objects_size(), 1);
    EXPECT_EQ(frame.objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    EXPECT_EQ(frame.objects(0).id(), 8);

    manyObjects(result, 1000, 2.0);
    result.objects[3].grasp = model::GraspState::FreeHand; // fields back to their defaults
    result.objects[3].hand = -1;
    result.objects[3].linear_increment = model::Vec3(0.0);
    timing.seq = 3;
    const long before = g_allocations.load();
    buildFrame(run.model, result, timing, frame);
    EXPECT_EQ(g_allocations.load() - before, 0) << "the objects came back with their messages";
    v1::Frame fresh;
    buildFrame(run.model, result, timing, fresh);
    ASSERT_EQ(frame.objects_size(), 1000);
    EXPECT_EQ(frame.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(frame.objects(3).SerializeAsString(), fresh.objects(3).SerializeAsString());
    EXPECT_EQ(frame.SerializeAsString(), fresh.SerializeAsString());
}

// A sensor's further contacts go and come back (a second object touched, let go, touched):
// the frame that has them again takes back the ones it dropped, whole, as it does objects.
TEST(Frame, ASensorsContactsThatComeBackAllocateNothing) {
    ScenarioRunner run("press-two-boxes", model::Mode::Contact);
    run.runUntil(0.05); // a result with its sensors
    model::TickResult result = run.result;
    ASSERT_GT(result.hands[0].sensor_count, 0);
    model::SensorResult& s = result.hands[0].sensors[0];
    s.also_count = 2;
    for (int j = 0; j < 2; ++j) {
        model::ContactResult& c = s.also[static_cast<std::size_t>(j)];
        c.state = model::SensorState::Contact;
        c.object_id = 7 + j;
        c.corrected_centre = model::Vec3(0.01 * j, 0.02, 0.03);
        c.normal = model::Vec3(0.0, 0.0, 1.0);
        c.profile.fc = 0.5 + j;
    }
    v1::Frame frame;
    buildFrame(run.model, result, FrameTiming{}, frame);
    ASSERT_EQ(frame.sensors(0).also_size(), 2);
    s.also_count = 0;
    buildFrame(run.model, result, FrameTiming{}, frame);
    ASSERT_EQ(frame.sensors(0).also_size(), 0);
    s.also_count = 2;
    s.also[1].profile.fc = 4.0;
    const long before = g_allocations.load();
    buildFrame(run.model, result, FrameTiming{}, frame);
    EXPECT_EQ(g_allocations.load() - before, 0) << "the contacts came back with their messages";
    v1::Frame fresh;
    buildFrame(run.model, result, FrameTiming{}, fresh);
    ASSERT_EQ(frame.sensors(0).also_size(), 2);
    EXPECT_EQ(frame.sensors(0).also(1).fc(), 4.0);
    EXPECT_EQ(frame.SerializeAsString(), fresh.SerializeAsString());
}

// A sensor on two objects streams the second contact beside the first.
TEST(Frame, ASensorOnTwoObjectsCarriesBoth) {
    ScenarioRunner run("press-two-boxes", model::Mode::Contact);
    run.runUntil(1.2);
    const model::SensorResult& s =
        run.result.hands[0].sensors[model::fingerSensorIndex(model::kIndex, 2)];
    ASSERT_EQ(s.also_count, 1);
    v1::Frame frame;
    buildFrame(run.model, run.result, FrameTiming{}, frame);
    const v1::SensorFrame& w = frame.sensors(model::fingerSensorIndex(model::kIndex, 2));
    ASSERT_EQ(w.also_size(), 1);
    EXPECT_EQ(w.also(0).object_id(), s.also[0].object_id);
    EXPECT_NE(w.also(0).object_id(), w.object_id());
    EXPECT_EQ(w.also(0).state(), toProto(s.also[0].state));
    EXPECT_EQ(w.also(0).fc(), s.also[0].profile.fc);
    expectVec(w.also(0).corrected_centre(), s.also[0].corrected_centre);
    expectVec(w.also(0).normal(), s.also[0].normal);
    // Once it lets go, the list empties again (the frame is reused).
    run.runUntil(3.9);
    buildFrame(run.model, run.result, FrameTiming{}, frame);
    EXPECT_EQ(frame.sensors(model::fingerSensorIndex(model::kIndex, 2)).also_size(), 0);
}

TEST(Welcome, SaysWhichHand) {
    ScenarioRunner right("roll-sphere");
    EXPECT_EQ(buildWelcome(right.model, right.state.objects, WelcomeInfo{}).hand().side(),
              v1::HAND_SIDE_RIGHT);
    right.model.hands[0] = model::HandGeometry::defaults(false, model::Side::Left);
    const v1::Welcome w = buildWelcome(right.model, right.state.objects, WelcomeInfo{});
    EXPECT_EQ(w.hand().side(), v1::HAND_SIDE_LEFT);
    EXPECT_EQ(w.protocol_minor(), kProtocolMinor);
    EXPECT_GE(kProtocolMinor, 3u) << "side, mu_over, tau, torsor and the sensor fields are minor 3";
}

// Params both ways; a recording made before mu_over, tau and torsor existed replays with what
// that version ran: the per-step mu and the plain sums.
TEST(Convert, ParamsRoundTripAndOldRecordingsMeanThePapersForms) {
    model::Params p;
    p.tau = 0.08;
    p.mu_over = model::MuOver::Tau;
    p.torsor = model::Torsor::Mean;
    v1::Params w;
    toProto(p, w);
    const model::Params back = fromProto(w);
    EXPECT_EQ(back.tau, 0.08);
    EXPECT_EQ(back.mu_over, model::MuOver::Tau);
    EXPECT_EQ(back.torsor, model::Torsor::Mean);
    w.clear_mu_over();
    w.clear_tau();
    w.clear_torsor();
    const model::Params old = fromProto(w);
    EXPECT_EQ(old.mu_over, model::MuOver::Step);
    EXPECT_EQ(old.torsor, model::Torsor::Sum);
    EXPECT_EQ(old.tau, model::Params{}.tau);
}

TEST(Convert, ObjectsRoundTripAndBadOnesAreRefused) {
    model::Object o;
    o.id = 42;
    o.shape.kind = model::ShapeKind::Box;
    o.shape.half_extents = model::Vec3(0.01, 0.02, 0.03);
    o.world_from_object.position = model::Vec3(0.1, -0.2, 0.3);
    o.world_from_object.orientation = glm::normalize(model::Quat(0.9, 0.1, -0.3, 0.2));
    o.mu_max = 0.7;
    v1::Object wire;
    toProto(o, wire);
    std::string error;
    const auto back = objectFromProto(wire, error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(back->id, 42);
    EXPECT_EQ(back->shape.half_extents, o.shape.half_extents);
    EXPECT_EQ(back->world_from_object.position, o.world_from_object.position);
    EXPECT_NEAR(back->world_from_object.orientation.w, o.world_from_object.orientation.w, 1e-15);
    EXPECT_EQ(back->mu_max, 0.7);

    v1::Object bad = wire;
    bad.mutable_shape()->mutable_half_extents()->set_y(-1.0);
    EXPECT_FALSE(objectFromProto(bad, error));
    EXPECT_FALSE(error.empty());
    bad = wire;
    bad.set_mu_max(-0.1);
    EXPECT_FALSE(objectFromProto(bad, error));

    // -1 means "no object" in frames, so an object may not have it (nor any negative id).
    bad = wire;
    bad.set_id(-1);
    EXPECT_FALSE(objectFromProto(bad, error));
    EXPECT_EQ(error, "object -1: id: expected an integer in 0..2147483647");
    bad.set_id(-2147483647 - 1);
    EXPECT_FALSE(objectFromProto(bad, error));
    bad.set_id(0);
    ASSERT_TRUE(objectFromProto(bad, error)) << error;
    bad.set_id(2147483647);
    EXPECT_EQ(objectFromProto(bad, error)->id, 2147483647);
}

} // namespace
} // namespace handd::messages
