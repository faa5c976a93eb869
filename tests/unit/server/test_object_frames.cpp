// Frames with their objects from a mirror: every field but the objects as the loop's frame had
// them, the objects changed since a base (COMPLETE when that is all of them), each contents
// subset; FrameEncodings keeps one per publication, base and contents.
// links: handd_server
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "daemon/server/frame_encoding.hpp"

using namespace handd;
using namespace handd::server;

namespace {

v1::ObjectFrame object(int id, double x) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.mutable_world_from_object()->mutable_position()->set_x(x);
    o.mutable_linear_increment()->set_y(x / 2);
    o.set_grasp(v1::GRASP_STATE_GRASPING);
    return o;
}

// A frame as the loop makes one, its objects those changed since seq - 1.
v1::Frame loopFrame(std::uint64_t seq, const std::vector<v1::ObjectFrame>& changed) {
    v1::Frame f;
    f.set_seq(seq);
    f.set_tick(seq + 3);
    f.set_tick_monotonic_ns(1'000'000 + static_cast<std::int64_t>(seq));
    f.mutable_glove()->set_age_ns(1500);
    f.mutable_measured()->add_joint_angles(0.5);
    f.mutable_corrected()->add_joint_angles(0.25);
    for (int i = 0; i < 3; ++i)
        f.add_sensors()->set_index(i);
    for (const auto& o : changed)
        *f.add_objects() = o;
    f.add_openxr_joints()->set_radius(0.01);
    f.mutable_wrist()->set_filter_on(true);
    f.set_objects_scope(v1::OBJECTS_SCOPE_CHANGED);
    f.set_objects_base_seq(seq - 1);
    return f;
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

// A mirror of objects 10, 20, 30 (COMPLETE at seq 1), then 20 changed at 2, 30 at 3.
struct Scene {
    wire::ObjectMirror mirror;
    v1::Frame frame3;
    Scene() {
        v1::Frame first = loopFrame(1, {object(10, 1), object(20, 2), object(30, 3)});
        first.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
        first.clear_objects_base_seq();
        mirror.apply(first);
        mirror.apply(loopFrame(2, {object(20, 2.2)}));
        frame3 = loopFrame(3, {object(30, 3.3)});
        mirror.apply(frame3);
    }
};

} // namespace

TEST(ObjectFrames, BaseZeroIsEveryObjectAndEveryOtherFieldAsItWas) {
    Scene s;
    const auto whole = encodeFrameMessage(s.frame3);
    const v1::Frame got = readFrame(*objectsFrameMessage(whole, kAllContents, s.mirror, 0));
    v1::Frame expected = s.frame3;
    expected.clear_objects();
    for (const auto& o : {object(10, 1), object(20, 2.2), object(30, 3.3)})
        *expected.add_objects() = o;
    expected.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
    expected.clear_objects_base_seq();
    EXPECT_EQ(got.SerializeAsString(), expected.SerializeAsString())
        << got.DebugString() << "\nexpected\n"
        << expected.DebugString();
}

TEST(ObjectFrames, ABaseListsWhatChangedSinceInSceneOrder) {
    Scene s;
    const auto whole = encodeFrameMessage(s.frame3);
    bool complete = true;
    const v1::Frame got =
        readFrame(*objectsFrameMessage(whole, kAllContents, s.mirror, 1, &complete));
    EXPECT_FALSE(complete);
    EXPECT_EQ(got.objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    EXPECT_EQ(got.objects_base_seq(), 1u);
    ASSERT_EQ(got.objects_size(), 2);
    EXPECT_EQ(got.objects(0).SerializeAsString(), object(20, 2.2).SerializeAsString());
    EXPECT_EQ(got.objects(1).SerializeAsString(), object(30, 3.3).SerializeAsString());
    EXPECT_EQ(got.sensors_size(), 3);
    EXPECT_TRUE(got.wrist().filter_on());
    // The base of the loop's own frame: the loop's objects.
    const v1::Frame same = readFrame(*objectsFrameMessage(whole, kAllContents, s.mirror, 2));
    EXPECT_EQ(same.SerializeAsString(), s.frame3.SerializeAsString());
}

TEST(ObjectFrames, SubsetsKeepTheirContentsAndWithoutObjectsNoScope) {
    Scene s;
    const auto whole = encodeFrameMessage(s.frame3);
    const ContentMask objects = 1u << v1::CONTENT_OBJECTS;
    const v1::Frame only = readFrame(*objectsFrameMessage(whole, objects, s.mirror, 0));
    EXPECT_EQ(only.objects_size(), 3);
    EXPECT_EQ(only.sensors_size(), 0);
    EXPECT_FALSE(only.has_measured());
    EXPECT_EQ(only.tick(), 6u);
    const ContentMask sensors = 1u << v1::CONTENT_SENSORS;
    const v1::Frame none = readFrame(*objectsFrameMessage(whole, sensors, s.mirror, 0));
    EXPECT_EQ(none.objects_size(), 0);
    EXPECT_EQ(none.objects_scope(), v1::OBJECTS_SCOPE_UNSPECIFIED);
    EXPECT_EQ(none.objects_base_seq(), 0u);
    EXPECT_EQ(none.sensors_size(), 3);
    // The loop's own frame cut the same way: no scope without the objects.
    const v1::Frame cut = readFrame(*frameSubsetMessage(whole, sensors));
    EXPECT_EQ(cut.objects_scope(), v1::OBJECTS_SCOPE_UNSPECIFIED);
}

TEST(ObjectFrames, EncodingsKeepOnePerPublicationBaseAndContents) {
    Scene s;
    FrameEncodings encodings;
    const auto a = encodings.getObjects(9, s.frame3, kAllContents, s.mirror, 0);
    const auto b = encodings.getObjects(9, s.frame3, kAllContents, s.mirror, 0);
    EXPECT_EQ(a, b) << "the same bytes for every session";
    const auto c = encodings.getObjects(9, s.frame3, kAllContents, s.mirror, 1);
    EXPECT_NE(a, c);
    EXPECT_EQ(readFrame(*c).objects_size(), 2);
    EXPECT_EQ(encodings.completeMade(), 1u) << "base 1 is no complete frame";
    // The loop's encoding of the publication is the source: made once.
    const auto whole = encodings.get(9, s.frame3, kAllContents);
    EXPECT_EQ(encodings.made(), 3u); // the whole frame, base 0, base 1
    EXPECT_EQ(readFrame(*whole).SerializeAsString(), s.frame3.SerializeAsString());
    // Publication 0: made each time, kept for none.
    const auto d = encodings.getObjects(0, s.frame3, kAllContents, s.mirror, 0);
    const auto e = encodings.getObjects(0, s.frame3, kAllContents, s.mirror, 0);
    EXPECT_NE(d, e);
    EXPECT_EQ(*d, *a);
}
