// handlog on a recording of object deltas (hand-built, as a daemon of minor 8 sends them):
// play and convert write what each frame carries and say its scope; with --all-objects every
// object of the scene kept through the recording, exactly the complete frames; handview's
// replay draws every object.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "clients/handlog/json/frame_json.hpp"
#include "clients/handview/stream/replay_stream.hpp"
#include "recording/session/session_recording.hpp"

using namespace handd;

namespace {

v1::ObjectFrame objectAt(int id, double version) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.mutable_world_from_object()->mutable_position()->set_x(id + version);
    o.mutable_world_from_object()->mutable_position()->set_y(0.125 * version);
    o.mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    o.set_grasp(version > 3 ? v1::GRASP_STATE_GRASPING : v1::GRASP_STATE_FREE_HAND);
    return o;
}

v1::Frame frameOf(std::uint64_t seq, v1::ObjectsScope scope, std::uint64_t base,
                  const std::vector<v1::ObjectFrame>& objects) {
    v1::Frame f;
    f.set_seq(seq);
    f.set_tick(seq);
    f.set_time_s(0.001 * static_cast<double>(seq));
    f.set_objects_scope(scope);
    f.set_objects_base_seq(base);
    for (const auto& o : objects)
        *f.add_objects() = o;
    return f;
}

// What the daemon sent, and the same frames complete.
struct Recorded {
    std::vector<v1::Frame> sent, complete;
};

Recorded deltas() {
    const auto C = v1::OBJECTS_SCOPE_COMPLETE;
    const auto D = v1::OBJECTS_SCOPE_CHANGED;
    Recorded r;
    r.sent = {frameOf(1, C, 0, {objectAt(5, 1), objectAt(6, 1), objectAt(7, 1)}),
              frameOf(2, D, 1, {objectAt(6, 2)}), frameOf(3, D, 2, {}),
              frameOf(4, D, 3, {objectAt(5, 4), objectAt(7, 4)})};
    r.complete = {r.sent[0], frameOf(2, C, 0, {objectAt(5, 1), objectAt(6, 2), objectAt(7, 1)}),
                  frameOf(3, C, 0, {objectAt(5, 1), objectAt(6, 2), objectAt(7, 1)}),
                  frameOf(4, C, 0, {objectAt(5, 4), objectAt(6, 2), objectAt(7, 4)})};
    return r;
}

std::string writeRecording(const std::vector<v1::Frame>& frames, const std::string& name) {
    const std::string path = ::testing::TempDir() + name + std::to_string(getpid()) + ".hdr";
    v1::Welcome w;
    w.set_protocol_major(1);
    w.set_protocol_minor(8);
    w.set_tick_rate_hz(1000);
    for (int id : {5, 6, 7}) {
        auto* o = w.mutable_scene()->add_objects();
        o->set_id(id);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.03);
    }
    w.mutable_subscription()->set_delivery(v1::DELIVERY_EVERY_FRAME);
    recording::SessionRecordingWriter writer(path, w);
    for (const auto& f : frames) {
        v1::ServerMessage m;
        *m.mutable_frame() = f;
        writer.write(m);
    }
    writer.close();
    return path;
}

std::string run(const std::string& args) {
    std::string out;
    FILE* p = popen((std::string(HANDLOG_BIN) + " " + args + " 2>/dev/null").c_str(), "r");
    char buf[65536];
    for (std::size_t n = 0; p && (n = std::fread(buf, 1, sizeof(buf), p)) > 0;)
        out.append(buf, n);
    EXPECT_EQ(p ? pclose(p) : -1, 0) << args;
    return out;
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

std::vector<std::vector<std::string>> csvOf(const std::string& path) {
    std::ifstream in(path);
    std::stringstream all;
    all << in.rdbuf();
    std::vector<std::vector<std::string>> rows;
    for (const auto& line : linesOf(all.str())) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream row(line);
        while (std::getline(row, cell, ','))
            cells.push_back(cell);
        if (!line.empty() && line.back() == ',')
            cells.emplace_back();
        rows.push_back(cells);
    }
    return rows;
}

} // namespace

TEST(HandlogDeltas, PlayPrintsWhatEachFrameCarried) {
    const auto r = deltas();
    const auto file = writeRecording(r.sent, "deltas-play");
    const auto out = linesOf(run("play " + file));
    ASSERT_EQ(out.size(), 4u);
    for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_EQ(out[i], handlog::reflectionJson(r.sent[i]));
    const auto second = nlohmann::json::parse(out[1]);
    EXPECT_EQ(second["objectsScope"], "OBJECTS_SCOPE_CHANGED");
    EXPECT_EQ(second["objectsBaseSeq"], "1");
    EXPECT_EQ(second["objects"].size(), 1u);
    std::filesystem::remove(file);
}

TEST(HandlogDeltas, PlayWithAllObjectsPrintsTheWholeScene) {
    const auto r = deltas();
    const auto file = writeRecording(r.sent, "deltas-all");
    const auto out = linesOf(run("play --all-objects " + file));
    ASSERT_EQ(out.size(), 4u);
    for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_EQ(out[i], handlog::reflectionJson(r.complete[i])) << "frame " << i;
    std::filesystem::remove(file);
}

TEST(HandlogDeltas, ConvertWritesTheChangedCellsAndTheScope) {
    const auto r = deltas();
    const auto file = writeRecording(r.sent, "deltas-csv");
    const std::string csv = file + ".csv";
    run("convert " + file + " --csv " + csv);
    const auto rows = csvOf(csv);
    ASSERT_EQ(rows.size(), 5u);
    // 6 leading columns, no sensors, 3 objects of 8, the scope.
    ASSERT_EQ(rows[0].size(), 6u + 24u + 1u);
    EXPECT_EQ(rows[0][6], "o5_x");
    EXPECT_EQ(rows[0][14], "o6_x");
    EXPECT_EQ(rows[0].back(), "objects_scope");
    for (const auto& row : rows)
        ASSERT_EQ(row.size(), rows[0].size());
    EXPECT_EQ(rows[1].back(), "complete");
    EXPECT_EQ(rows[1][6], "6");
    EXPECT_EQ(rows[2].back(), "changed");
    EXPECT_EQ(rows[2][6], "");   // o5 unchanged
    EXPECT_EQ(rows[2][14], "8"); // o6 moved: 6 + 2
    EXPECT_EQ(rows[2][22], "");  // o7 unchanged
    for (std::size_t c = 6; c < 30; ++c)
        EXPECT_EQ(rows[3][c], "") << "frame 3 changed nothing";
    EXPECT_EQ(rows[4][6], "9");
    EXPECT_EQ(rows[4][13], "GRASPING");
    EXPECT_EQ(rows[4][14], "");
    EXPECT_EQ(rows[4][22], "11");
    std::filesystem::remove(csv);

    run("convert --all-objects " + file + " --csv " + csv);
    const auto all = csvOf(csv);
    ASSERT_EQ(all.size(), 5u);
    for (std::size_t i = 1; i < all.size(); ++i) {
        EXPECT_EQ(all[i].back(), "complete");
        for (std::size_t c = 6; c < 30; ++c)
            EXPECT_NE(all[i][c], "") << "row " << i << " column " << all[0][c];
    }
    EXPECT_EQ(all[3][14], "8"); // o6 as of frame 2
    EXPECT_EQ(all[3][6], "6");
    std::filesystem::remove(csv);
    std::filesystem::remove(file);
}

// A delta on a frame the recording lacks (one cut out) is not applied to the scene: the rows
// after it keep the poses last known until a complete frame.
TEST(HandlogDeltas, AllObjectsAfterAGapKeepsTheLastKnownPoses) {
    auto r = deltas();
    r.sent.erase(r.sent.begin() + 1); // frame 2 lost: 3 is based on it
    const auto file = writeRecording(r.sent, "deltas-gap");
    const auto out = linesOf(run("play --all-objects " + file));
    ASSERT_EQ(out.size(), 3u);
    const auto last = nlohmann::json::parse(out[2]);
    EXPECT_EQ(last["objectsScope"], "OBJECTS_SCOPE_CHANGED") << "not current: not complete";
    ASSERT_EQ(last["objects"].size(), 3u);
    EXPECT_EQ(last["objects"][0]["worldFromObject"]["position"]["x"], 6.0); // frame 1's
    std::filesystem::remove(file);
}

// handview --replay (and its snapshots) draws a recorded frame with every object.
TEST(HandlogDeltas, HandviewReplaysEveryObject) {
    const auto r = deltas();
    const auto file = writeRecording(r.sent, "deltas-view");
    const auto got = view::recordedFrameAfter(file, 3);
    EXPECT_TRUE(got.reached);
    EXPECT_EQ(got.snapshot.frame.SerializeAsString(), r.complete[3].SerializeAsString());
    EXPECT_EQ(view::recordedFrameAfter(file, 1).snapshot.frame.SerializeAsString(),
              r.complete[1].SerializeAsString());
    std::filesystem::remove(file);
}
