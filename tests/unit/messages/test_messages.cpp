// Model results on the wire: every Frame field from its TickResult, the Welcome, the scene
// change event, conversions.
// links: handd_messages handd_sim
#include <gtest/gtest.h>

#include <cmath>

#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::messages {
namespace {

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

// The event of a new scene carries it exactly as a Welcome does, and the first frame of it.
TEST(SceneChanged, CarriesTheSceneAsTheWelcomeDoesAndItsFirstFrame) {
    ScenarioRunner run("press-two-boxes");
    std::vector<model::Object> objects = run.state.objects;
    ASSERT_EQ(objects.size(), 2u);
    objects[1].id = 42;
    objects[1].mu_max = 0.7;
    objects[1].world_from_object.position = model::Vec3(0.1, -0.2, 0.3);
    const v1::Event e = buildSceneChanged(objects, 1234, 987'654'321);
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
    const v1::Event none = buildSceneChanged({}, 5, 0);
    EXPECT_TRUE(none.has_scene_changed());
    EXPECT_EQ(none.scene_changed().scene().objects_size(), 0);
    EXPECT_GE(kProtocolMinor, 5u) << "scene_changed is minor 5";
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
}

} // namespace
} // namespace handd::messages
