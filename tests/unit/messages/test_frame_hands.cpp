// Frames and Welcomes of two hands (minor 9): `hands` carries each hand's own values, the top
// level hand 0's; a one-hand frame is, byte for byte, what the minor-8 builder made.
// links: handd_messages handd_sim
#include <gtest/gtest.h>

#include <array>

#include "messages/frame_builder.hpp"
#include "messages/openxr_joints.hpp"
#include "tests/unit/harness/scenario_runner.hpp"
#include "tests/unit/messages/minor8_frame_builder.hpp"

namespace handd::messages {
namespace {

// grasp-and-carry's hand as hand 0, a left hand half a metre away as hand 1, its fingers bent
// its own way: every value of hand 1 differs from hand 0's.
struct TwoHandRun {
    TwoHandRun()
        : one("grasp-and-carry", model::Mode::Coupled) {
        model = one.model;
        model.hands[1] = model::HandGeometry::defaults(true, model::Side::Left);
        model.hand_count = 2;
        state = model::makeState(model, one.scenario->scene());
        result = model::makeResult(state);
    }
    void runUntil(double t) {
        while (one.time() < t) {
            std::array<model::TickInput, 2> inputs{};
            inputs[0].time_s = inputs[1].time_s = one.time();
            inputs[0].world_from_tracker = one.scenario->worldFromTracker(one.time());
            inputs[0].measured = one.scenario->angles(one.time());
            inputs[1].world_from_tracker.position = model::Vec3(0.5, 0.1, 0.2);
            for (int j = 0; j < model::kJoints; ++j)
                inputs[1].measured[static_cast<std::size_t>(j)] = 0.02 * j;
            one.tick();
            model::step(model, state, inputs, result);
        }
    }
    handd::testing::ScenarioRunner one;
    model::Model model;
    model::State state;
    model::TickResult result;
};

FrameTiming twoHandTiming() {
    FrameTiming t;
    t.seq = 12;
    t.tick_monotonic_ns = 5'000'000;
    t.glove_sample_ns = 4'999'000;
    t.tracker_sample_ns = 4'998'000;
    t.glove_stale = false;
    t.tracker_stale = false;
    HandTiming& h1 = t.other_hands[0];
    h1.glove_sample_ns = 4'990'000;
    h1.tracker_sample_ns = -1; // hand 1's tracker has no sample yet
    h1.glove_stale = true;
    h1.raw_world_from_tracker.position = model::Vec3(0.5, 0.1, 0.25);
    h1.tracker_filtered = true;
    return t;
}

void expectPose(const v1::Pose& got, const model::Pose& want) {
    EXPECT_DOUBLE_EQ(got.position().x(), want.position.x);
    EXPECT_DOUBLE_EQ(got.position().y(), want.position.y);
    EXPECT_DOUBLE_EQ(got.position().z(), want.position.z);
    EXPECT_DOUBLE_EQ(got.orientation().w(), want.orientation.w);
    EXPECT_DOUBLE_EQ(got.orientation().x(), want.orientation.x);
}

} // namespace

TEST(FrameHands, ATwoHandResultGivesEachHandItsOwnValues) {
    TwoHandRun run;
    run.runUntil(1.0);
    const model::HandResult& h1 = run.result.hands[1];
    const FrameTiming timing = twoHandTiming();
    v1::Frame f;
    buildFrame(run.model, run.result, timing, f);
    ASSERT_EQ(f.hands_size(), 2);
    const v1::HandFrame& b = f.hands(1);
    EXPECT_EQ(f.hands(0).side(), v1::HAND_SIDE_RIGHT);
    EXPECT_EQ(b.side(), v1::HAND_SIDE_LEFT);
    // Timing: hand 1's glove 10 us old and stale, its tracker without a sample.
    EXPECT_TRUE(b.glove().valid());
    EXPECT_EQ(b.glove().age_ns(), 10'000);
    EXPECT_TRUE(b.glove().stale());
    EXPECT_FALSE(b.tracker().valid());
    EXPECT_TRUE(b.tracker().stale());
    EXPECT_EQ(f.glove().age_ns(), 1'000) << "the top level is hand 0's";
    EXPECT_FALSE(f.tracker().stale());
    // Postures: hand 1's angles and bones.
    ASSERT_EQ(b.measured().joint_angles_size(), model::kJoints);
    for (int j = 0; j < model::kJoints; ++j) {
        EXPECT_DOUBLE_EQ(b.measured().joint_angles(j),
                         h1.measured_angles[static_cast<std::size_t>(j)]);
        EXPECT_DOUBLE_EQ(b.corrected().joint_angles(j),
                         h1.corrected_angles[static_cast<std::size_t>(j)]);
    }
    expectPose(b.measured().world_from_wrist(), h1.measured_pose.world_from_wrist);
    EXPECT_DOUBLE_EQ(b.measured().world_from_wrist().position().x(), 0.5 + 0.0)
        << "hand 1's tracker at x = 0.5 with an identity tracker_from_wrist";
    ASSERT_EQ(b.corrected().bones_size(), 20);
    expectPose(b.corrected().bones(7), h1.corrected_pose.bone[1][3]);
    // Sensors: hand 1 has palm sensors, hand 0 none.
    ASSERT_EQ(b.sensors_size(), h1.sensor_count);
    EXPECT_GT(b.sensors_size(), f.sensors_size());
    const int last = b.sensors_size() - 1;
    EXPECT_EQ(b.sensors(last).index(), last);
    EXPECT_DOUBLE_EQ(b.sensors(last).displayed_centre().x(),
                     h1.sensors[static_cast<std::size_t>(last)].displayed_centre.x);
    EXPECT_EQ(b.sensors(last).state(), v1::SENSOR_STATE_FREE);
    // OpenXR joints from hand 1's geometry and corrected posture.
    std::array<XrJoint, kOpenXrJoints> joints;
    openXrJoints(run.model.hands[1], h1.corrected_pose, joints);
    ASSERT_EQ(b.openxr_joints_size(), kOpenXrJoints);
    expectPose(b.openxr_joints(10).pose(), joints[10].world_from_joint);
    EXPECT_DOUBLE_EQ(b.openxr_joints(10).radius(), joints[10].radius);
    // The wrist: raw = hand 1's tracker sample times its tracker_from_wrist, filtered = measured.
    EXPECT_DOUBLE_EQ(b.wrist().raw().position().z(), 0.25);
    expectPose(b.wrist().filtered(), h1.measured_pose.world_from_wrist);
    EXPECT_TRUE(b.wrist().filter_on());
    EXPECT_FALSE(f.wrist().filter_on());
    // Hand 0 twice, the same bytes at the top level and in hands[0].
    const v1::HandFrame& a = f.hands(0);
    EXPECT_EQ(a.measured().SerializeAsString(), f.measured().SerializeAsString());
    EXPECT_EQ(a.corrected().SerializeAsString(), f.corrected().SerializeAsString());
    EXPECT_EQ(a.glove().SerializeAsString(), f.glove().SerializeAsString());
    EXPECT_EQ(a.tracker().SerializeAsString(), f.tracker().SerializeAsString());
    EXPECT_EQ(a.wrist().SerializeAsString(), f.wrist().SerializeAsString());
    ASSERT_EQ(a.sensors_size(), f.sensors_size());
    for (int i = 0; i < a.sensors_size(); ++i)
        EXPECT_EQ(a.sensors(i).SerializeAsString(), f.sensors(i).SerializeAsString());
    ASSERT_EQ(a.openxr_joints_size(), f.openxr_joints_size());
    EXPECT_EQ(a.openxr_joints(3).SerializeAsString(), f.openxr_joints(3).SerializeAsString());
    EXPECT_NE(a.corrected().SerializeAsString(), b.corrected().SerializeAsString());
}

TEST(FrameHands, AnObjectNamesTheHandOfItsGraspState) {
    TwoHandRun run;
    run.runUntil(0.05);
    ASSERT_FALSE(run.result.objects.empty());
    model::TickResult r = run.result;
    r.changed_count = 0; // every object: FrameObjects::All
    r.objects[0].grasp = model::GraspState::SecureGrasp;
    r.objects[0].hand = 1;
    v1::Frame f;
    buildFrame(run.model, r, twoHandTiming(), f, FrameObjects::All);
    EXPECT_EQ(f.objects(0).grasp(), v1::GRASP_STATE_SECURE_GRASP);
    EXPECT_EQ(f.objects(0).hand(), 1u);
    r.objects[0].grasp = model::GraspState::Grasping;
    r.objects[0].hand = 0;
    buildFrame(run.model, r, twoHandTiming(), f, FrameObjects::All);
    EXPECT_EQ(f.objects(0).hand(), 0u);
    r.objects[0].grasp = model::GraspState::FreeHand;
    r.objects[0].hand = -1; // the model's "no hand": 0 on the wire, never encoded
    buildFrame(run.model, r, twoHandTiming(), f, FrameObjects::All);
    EXPECT_EQ(f.objects(0).hand(), 0u);
    EXPECT_EQ(f.objects(0).ByteSizeLong(), [&] {
        v1::ObjectFrame o = f.objects(0);
        o.clear_hand();
        return o.ByteSizeLong();
    }());
}

TEST(FrameHands, AWelcomeOfTwoHandsDescribesEach) {
    TwoHandRun run;
    WelcomeInfo info;
    const v1::Welcome w = buildWelcome(run.model, run.one.scenario->scene(), info);
    ASSERT_EQ(w.hands_size(), 2);
    EXPECT_EQ(w.hands(0).SerializeAsString(), w.hand().SerializeAsString());
    EXPECT_EQ(w.hands(1).side(), v1::HAND_SIDE_LEFT);
    EXPECT_EQ(w.hands(1).sensors_size(), run.model.hands[1].sensor_count);
    EXPECT_GT(w.hands(1).sensors_size(), w.hand().sensors_size());
    EXPECT_EQ(w.protocol_minor(), 10u);
}

// A frame reused from a two-hand tick for a one-hand one loses its `hands`.
TEST(FrameHands, AOneHandResultLeavesNoHands) {
    TwoHandRun run;
    run.runUntil(0.02);
    v1::Frame f;
    buildFrame(run.model, run.result, twoHandTiming(), f);
    ASSERT_EQ(f.hands_size(), 2);
    model::Model one = run.model;
    one.hand_count = 1;
    model::TickResult r = run.result;
    r.hand_count = 1;
    buildFrame(one, r, twoHandTiming(), f);
    EXPECT_EQ(f.hands_size(), 0);
    EXPECT_EQ(buildWelcome(one, run.one.scenario->scene(), {}).hands_size(), 0);
}

// The bytes a minor-8 client was sent: a one-hand daemon's frames and Welcome, through
// scenarios that touch, grasp and carry, are exactly the frozen minor-8 builder's.
TEST(FrameHands, AOneHandFrameIsByteForByteTheMinor8Frame) {
    for (const char* name : {"roll-sphere", "grasp-and-carry", "demo"}) {
        SCOPED_TRACE(name);
        handd::testing::ScenarioRunner run(name, model::Mode::Coupled);
        FrameTiming timing;
        timing.tick_wall_ns = 1'700'000'000'000'000'000;
        timing.raw_world_from_tracker.position = model::Vec3(0.01, 0.02, 0.03);
        v1::Frame now, then, now_all, then_all;
        int compared = 0;
        while (run.time() < 2.0) {
            run.tick();
            timing.seq = run.ticks;
            timing.tick_monotonic_ns = static_cast<std::int64_t>(run.ticks) * 1'000'000;
            timing.glove_sample_ns = timing.tick_monotonic_ns - 700;
            timing.tracker_sample_ns = run.ticks % 3 == 0 ? -1 : timing.tick_monotonic_ns - 900;
            timing.glove_stale = run.ticks % 5 == 0;
            timing.tracker_filtered = run.ticks % 2 == 0;
            buildFrame(run.model, run.result, timing, now);
            handd::testing::minor8::buildFrame(run.model, run.result, timing, then,
                                               FrameObjects::Changed);
            ASSERT_EQ(now.SerializeAsString(), then.SerializeAsString()) << run.ticks;
            if (run.ticks % 50 == 0) {
                buildFrame(run.model, run.result, timing, now_all, FrameObjects::All);
                handd::testing::minor8::buildFrame(run.model, run.result, timing, then_all,
                                                   FrameObjects::All);
                ASSERT_EQ(now_all.SerializeAsString(), then_all.SerializeAsString()) << run.ticks;
            }
            ++compared;
        }
        EXPECT_EQ(compared, 2000);
        EXPECT_GT(now.sensors_size(), 0);
        WelcomeInfo info;
        info.daemon_version = "x";
        EXPECT_EQ(buildWelcome(run.model, run.scenario->scene(), info).SerializeAsString(),
                  handd::testing::minor8::buildWelcome(run.model, run.scenario->scene(), info)
                      .SerializeAsString());
    }
}

} // namespace handd::messages
