// The frame dump (--record-frames) of frames with object deltas: each frame written lists every
// object as the deltas so far left it (OBJECTS_SCOPE_COMPLETE), its other fields as they came.
// links: handd_runtime
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "daemon/runtime/frame_recorder.hpp"
#include "wire/framing.hpp"

using namespace handd;

namespace {

v1::ObjectFrame object(int id, double x) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.mutable_world_from_object()->mutable_position()->set_x(x);
    return o;
}

std::shared_ptr<v1::Frame> frame(std::uint64_t seq, bool complete,
                                 const std::vector<v1::ObjectFrame>& objects) {
    auto f = std::make_shared<v1::Frame>();
    f->set_seq(seq);
    f->set_tick(seq * 10);
    f->add_sensors()->set_index(static_cast<int>(seq));
    for (const auto& o : objects)
        *f->add_objects() = o;
    f->set_objects_scope(complete ? v1::OBJECTS_SCOPE_COMPLETE : v1::OBJECTS_SCOPE_CHANGED);
    if (!complete)
        f->set_objects_base_seq(seq - 1);
    return f;
}

std::vector<v1::Frame> readDump(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<v1::Frame> out;
    std::string bytes;
    while (wire::readDelimited(in, 1 << 20, bytes) == wire::StreamStatus::Message) {
        out.emplace_back();
        EXPECT_TRUE(out.back().ParseFromString(bytes));
    }
    return out;
}

std::vector<double> xs(const v1::Frame& f) {
    std::vector<double> out;
    for (const auto& o : f.objects())
        out.push_back(o.world_from_object().position().x());
    return out;
}

} // namespace

TEST(FrameDump, EveryFrameListsEveryObjectAsTheDeltasLeftIt) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("handd-dump-" + std::to_string(getpid()) + ".frames"))
                                 .string();
    {
        runtime::FrameRecorder recorder(path);
        EXPECT_TRUE(recorder.push(frame(1, true, {object(5, 1), object(6, 2), object(7, 3)})));
        EXPECT_TRUE(recorder.push(frame(2, false, {object(6, 2.5)})));
        EXPECT_TRUE(recorder.push(frame(3, false, {})));
        EXPECT_TRUE(recorder.push(frame(4, false, {object(5, 1.5), object(7, 3.5)})));
        EXPECT_TRUE(recorder.push(frame(5, true, {object(9, 9)}))); // a new scene
        EXPECT_TRUE(recorder.push(frame(6, false, {object(9, 9.5)})));
        recorder.stop();
    }
    const auto frames = readDump(path);
    std::filesystem::remove(path);
    ASSERT_EQ(frames.size(), 6u);
    const std::vector<std::vector<double>> want = {{1, 2, 3},       {1, 2.5, 3}, {1, 2.5, 3},
                                                   {1.5, 2.5, 3.5}, {9},         {9.5}};
    for (std::size_t i = 0; i < frames.size(); ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(frames[i].seq(), i + 1);
        EXPECT_EQ(frames[i].tick(), (i + 1) * 10);
        ASSERT_EQ(frames[i].sensors_size(), 1);
        EXPECT_EQ(frames[i].objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
        EXPECT_EQ(frames[i].objects_base_seq(), 0u);
        EXPECT_EQ(xs(frames[i]), want[i]);
    }
    EXPECT_EQ(frames[3].objects(2).id(), 7);
}
