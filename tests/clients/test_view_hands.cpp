// handview's scene of two hands (minor 9): each hand's bones, joints, ghost and sensors, each
// sized by its own HandModel; a one-hand frame drawn as before.
#include <gtest/gtest.h>

#include "clients/handview/scene/frame_scene.hpp"
#include "recording/session/session_recording.hpp"

using namespace handd;
using namespace handd::view;

namespace {

constexpr double kShift = 0.4; // m: hand 1 is hand 0 moved along x

void shift(v1::Vec3& v) {
    v.set_x(v.x() + kShift);
}
void shift(v1::HandState& h) {
    shift(*h.mutable_world_from_wrist()->mutable_position());
    for (auto& b : *h.mutable_bones())
        shift(*b.mutable_position());
}

struct TwoHands {
    v1::Welcome one_welcome, welcome;
    v1::Frame one, frame;
};

// The recording's first touching frame as hand 0, the same moved 0.4 m as hand 1, which is
// left and has sensors twice the radius.
TwoHands twoHands() {
    recording::SessionRecordingReader reader(HANDD_TEST_DATA "/roll-sphere.hdr");
    TwoHands t;
    t.one_welcome = reader.welcome();
    v1::ServerMessage m;
    while (reader.next(m))
        if (m.has_frame() && m.frame().sensors_size() > 0 && m.frame().has_corrected()) {
            t.one = m.frame();
            break;
        }
    t.welcome = t.one_welcome;
    *t.welcome.add_hands() = t.welcome.hand();
    auto& left = *t.welcome.add_hands();
    left = t.welcome.hand();
    left.set_side(v1::HAND_SIDE_LEFT);
    for (auto& s : *left.mutable_sensors())
        s.set_radius(2 * s.radius());
    t.frame = t.one;
    for (int h = 0; h < 2; ++h) {
        v1::HandFrame& hand = *t.frame.add_hands();
        hand.set_side(h == 0 ? v1::HAND_SIDE_RIGHT : v1::HAND_SIDE_LEFT);
        *hand.mutable_measured() = t.one.measured();
        *hand.mutable_corrected() = t.one.corrected();
        *hand.mutable_sensors() = t.one.sensors();
        *hand.mutable_openxr_joints() = t.one.openxr_joints();
        if (h == 1) {
            shift(*hand.mutable_measured());
            shift(*hand.mutable_corrected());
            for (auto& s : *hand.mutable_sensors())
                shift(*s.mutable_displayed_centre());
            for (auto& j : *hand.mutable_openxr_joints())
                shift(*j.mutable_pose()->mutable_position());
        }
    }
    return t;
}

} // namespace

TEST(ViewHands, EachHandsBonesAndSensorsWhereThatHandIs) {
    const TwoHands t = twoHands();
    const FrameScene one = buildScene(t.one_welcome, t.one, {});
    const FrameScene two = buildScene(t.welcome, t.frame, {});
    ASSERT_EQ(one.hand_capsules.size(), 23u);
    ASSERT_EQ(two.hand_capsules.size(), 46u);
    EXPECT_EQ(two.hand.size(), 2 * one.hand.size());
    for (std::size_t i = 0; i < 23; ++i) {
        EXPECT_EQ(two.hand_capsules[i].a, one.hand_capsules[i].a) << i;
        EXPECT_NEAR(two.hand_capsules[23 + i].a.x, one.hand_capsules[i].a.x + kShift, 1e-12) << i;
        EXPECT_DOUBLE_EQ(two.hand_capsules[23 + i].a.y, one.hand_capsules[i].a.y) << i;
    }
    const std::size_t n = one.sensor_marks.size();
    ASSERT_EQ(n, 15u);
    ASSERT_EQ(two.sensor_marks.size(), 2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const SensorMark& a = two.sensor_marks[i];
        const SensorMark& b = two.sensor_marks[n + i];
        EXPECT_EQ(a.hand, 0);
        EXPECT_EQ(b.hand, 1);
        EXPECT_EQ(b.index, a.index);
        EXPECT_EQ(b.state, a.state);
        EXPECT_NEAR(b.centre.x, a.centre.x + kShift, 1e-12);
        EXPECT_DOUBLE_EQ(a.half_size, one.sensor_marks[i].half_size);
        EXPECT_DOUBLE_EQ(b.half_size, 2 * a.half_size) << "hand 1's own sensor radii";
    }
    EXPECT_EQ(two.sensors.size(), 2 * one.sensors.size());
    // The camera frames both hands: its centre between them.
    EXPECT_GT(two.centre.x, one.centre.x + 0.1);
    EXPECT_GT(two.radius, one.radius + 0.1);
}

TEST(ViewHands, EachHandsJointsAndGhost) {
    const TwoHands t = twoHands();
    SceneOptions options;
    options.style = HandStyle::OpenXrJoints;
    options.ghost = true;
    const FrameScene one = buildScene(t.one_welcome, t.one, options);
    const FrameScene two = buildScene(t.welcome, t.frame, options);
    EXPECT_EQ(one.hand_capsules.size(), 50u);
    EXPECT_EQ(two.hand_capsules.size(), 100u);
    EXPECT_NEAR(two.hand_capsules[50].a.x, one.hand_capsules[0].a.x + kShift, 1e-12);
    EXPECT_EQ(two.ghost.size(), 2 * one.ghost.size());
}

// A one-hand frame of a minor-9 daemon has no hands: drawn from its top level as before.
TEST(ViewHands, AOneHandFrameIsDrawnAsBefore) {
    const TwoHands t = twoHands();
    v1::Frame f = t.frame;
    f.clear_hands();
    const FrameScene a = buildScene(t.one_welcome, t.one, {});
    const FrameScene b = buildScene(t.one_welcome, f, {});
    ASSERT_EQ(a.sensor_marks.size(), b.sensor_marks.size());
    EXPECT_EQ(a.hand_capsules.size(), b.hand_capsules.size());
    EXPECT_EQ(a.centre, b.centre);
}
