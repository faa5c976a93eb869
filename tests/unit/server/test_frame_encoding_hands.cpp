// Frame encodings of two-hand frames (minor 9): a subscription's contents apply to every hand,
// to Frame.hands' fields as to the top level's, in subsets and in frames of object deltas.
// links: handd_server
#include <string>

#include <gtest/gtest.h>

#include "daemon/server/frame_encoding.hpp"

using namespace handd;
using namespace handd::server;

namespace {

void pose(v1::Pose& p, double v) {
    p.mutable_position()->set_x(v);
    p.mutable_position()->set_y(-v);
    p.mutable_orientation()->set_w(1);
}

void handState(v1::HandState& h, double v) {
    for (int j = 0; j < 20; ++j)
        h.add_joint_angles(v + j);
    pose(*h.mutable_world_from_wrist(), v);
    for (int b = 0; b < 20; ++b)
        pose(*h.add_bones(), v + b);
}

// Every field of one hand, its values from `v`.
void handFrame(v1::HandFrame& h, double v, v1::HandSide side) {
    h.set_side(side);
    h.mutable_glove()->set_valid(true);
    h.mutable_glove()->set_age_ns(static_cast<std::int64_t>(1000 * v));
    h.mutable_tracker()->set_stale(true);
    handState(*h.mutable_measured(), v);
    handState(*h.mutable_corrected(), v + 0.5);
    for (int i = 0; i < 15; ++i) {
        auto& s = *h.add_sensors();
        s.set_index(i);
        s.set_fc(v * i);
    }
    for (int j = 0; j < 26; ++j) {
        auto& p = *h.add_openxr_joints();
        pose(*p.mutable_pose(), v + j);
        p.set_radius(0.01);
    }
    pose(*h.mutable_wrist()->mutable_raw(), v);
    h.mutable_wrist()->set_filter_on(true);
}

// A two-hand frame as the builder makes one: hand 0 at the top level and in hands[0].
v1::Frame twoHandFrame(std::uint64_t seq) {
    v1::Frame f;
    f.set_seq(seq);
    f.set_tick_monotonic_ns(1'000'000 + static_cast<std::int64_t>(seq));
    v1::HandFrame h0;
    handFrame(h0, 1, v1::HAND_SIDE_RIGHT);
    *f.mutable_glove() = h0.glove();
    *f.mutable_tracker() = h0.tracker();
    *f.mutable_measured() = h0.measured();
    *f.mutable_corrected() = h0.corrected();
    *f.mutable_sensors() = h0.sensors();
    *f.mutable_openxr_joints() = h0.openxr_joints();
    *f.mutable_wrist() = h0.wrist();
    *f.add_hands() = h0;
    handFrame(*f.add_hands(), 2, v1::HAND_SIDE_LEFT);
    for (int id : {7, 8}) {
        auto& o = *f.add_objects();
        o.set_id(id);
        pose(*o.mutable_world_from_object(), id);
        o.set_grasp(v1::GRASP_STATE_SECURE_GRASP);
        o.set_hand(id == 8 ? 1u : 0u);
    }
    f.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
    return f;
}

bool has(ContentMask contents, v1::Content c) {
    return (contents & (1u << c)) != 0;
}

// The subset the long way: the frame with the parts not asked for cleared, in every hand.
v1::Frame subsetByCopy(const v1::Frame& frame, ContentMask contents) {
    v1::Frame out = frame;
    auto cut = [&](auto& m) {
        if (!has(contents, v1::CONTENT_MEASURED_HAND))
            m.clear_measured();
        if (!has(contents, v1::CONTENT_CORRECTED_HAND))
            m.clear_corrected();
        if (!has(contents, v1::CONTENT_SENSORS))
            m.clear_sensors();
        if (!has(contents, v1::CONTENT_OPENXR_JOINTS))
            m.clear_openxr_joints();
    };
    cut(out);
    for (auto& h : *out.mutable_hands())
        cut(h);
    if (!has(contents, v1::CONTENT_OBJECTS)) {
        out.clear_objects();
        out.clear_objects_scope();
        out.clear_objects_base_seq();
    }
    return out;
}

v1::Frame readFrame(const std::string& bytes) {
    wire::DelimitedReader reader(1 << 20);
    reader.append(bytes.data(), bytes.size());
    std::string_view message;
    EXPECT_EQ(reader.next(message), wire::ReadStatus::Message);
    EXPECT_EQ(reader.buffered(), 0u);
    v1::ServerMessage m;
    EXPECT_TRUE(m.ParseFromArray(message.data(), static_cast<int>(message.size())));
    return m.frame();
}

} // namespace

TEST(FrameEncodingHands, EverySubsetCutsEveryHandToItsContents) {
    const v1::Frame frame = twoHandFrame(9);
    const auto whole = encodeFrameMessage(frame);
    for (ContentMask mask = 2; mask < 64; mask += 2) {
        SCOPED_TRACE(mask);
        const auto subset = frameSubsetMessage(whole, mask);
        const v1::Frame got = readFrame(*subset);
        // The same bytes as protobuf writes for the cut frame: nothing reordered or lost.
        EXPECT_EQ(subset->substr(subset->size() - got.ByteSizeLong()), got.SerializeAsString());
        EXPECT_EQ(got.SerializeAsString(), subsetByCopy(frame, mask).SerializeAsString());
        ASSERT_EQ(got.hands_size(), 2) << "every hand stays, with its side, timing and wrist";
        EXPECT_EQ(got.hands(1).side(), v1::HAND_SIDE_LEFT);
        EXPECT_EQ(got.hands(1).glove().age_ns(), 2000);
        EXPECT_TRUE(got.hands(1).wrist().filter_on());
        EXPECT_EQ(got.hands(1).sensors_size(), has(mask, v1::CONTENT_SENSORS) ? 15 : 0);
        EXPECT_EQ(got.hands(1).has_corrected(), has(mask, v1::CONTENT_CORRECTED_HAND));
        EXPECT_EQ(got.hands(0).has_measured(), has(mask, v1::CONTENT_MEASURED_HAND));
        EXPECT_EQ(got.hands(1).openxr_joints_size(), has(mask, v1::CONTENT_OPENXR_JOINTS) ? 26 : 0);
    }
    // Objects only: each hand is its side, timing and wrist.
    const v1::Frame objects = readFrame(*frameSubsetMessage(whole, 1u << v1::CONTENT_OBJECTS));
    EXPECT_EQ(objects.objects(1).hand(), 1u);
    EXPECT_EQ(objects.hands(1).ByteSizeLong(), [&] {
        v1::HandFrame h;
        h.set_side(v1::HAND_SIDE_LEFT);
        *h.mutable_glove() = frame.hands(1).glove();
        *h.mutable_tracker() = frame.hands(1).tracker();
        *h.mutable_wrist() = frame.hands(1).wrist();
        return h.ByteSizeLong();
    }());
}

TEST(FrameEncodingHands, FramesOfObjectDeltasCutEveryHandToo) {
    v1::Frame first = twoHandFrame(1);
    wire::ObjectMirror mirror;
    mirror.apply(first);
    v1::Frame second = twoHandFrame(2);
    second.mutable_objects()->DeleteSubrange(0, 1); // only object 8 changed
    second.mutable_objects(0)->mutable_world_from_object()->mutable_position()->set_x(8.5);
    second.set_objects_scope(v1::OBJECTS_SCOPE_CHANGED);
    second.set_objects_base_seq(1);
    mirror.apply(second);
    const auto whole = encodeFrameMessage(second);
    const ContentMask sensors_objects = (1u << v1::CONTENT_SENSORS) | (1u << v1::CONTENT_OBJECTS);
    const v1::Frame got = readFrame(*objectsFrameMessage(whole, sensors_objects, mirror, 0));
    EXPECT_EQ(got.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    ASSERT_EQ(got.objects_size(), 2);
    EXPECT_EQ(got.objects(1).hand(), 1u);
    EXPECT_DOUBLE_EQ(got.objects(1).world_from_object().position().x(), 8.5);
    ASSERT_EQ(got.hands_size(), 2);
    EXPECT_EQ(got.hands(1).sensors_size(), 15);
    EXPECT_FALSE(got.hands(1).has_measured());
    EXPECT_FALSE(got.hands(0).has_corrected());
    EXPECT_EQ(got.hands(1).openxr_joints_size(), 0);
    EXPECT_EQ(got.hands(1).side(), v1::HAND_SIDE_LEFT);
    // Without CONTENT_OBJECTS: the subset's, hands cut the same way.
    const ContentMask measured = 1u << v1::CONTENT_MEASURED_HAND;
    const v1::Frame m = readFrame(*objectsFrameMessage(whole, measured, mirror, 0));
    EXPECT_EQ(m.objects_size(), 0);
    EXPECT_TRUE(m.hands(1).has_measured());
    EXPECT_EQ(m.hands(1).sensors_size(), 0);
}
