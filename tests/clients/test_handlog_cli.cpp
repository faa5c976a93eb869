// handlog as a user runs it: --contents against the real daemon, a bad content name, a scene
// change printed and recorded, `play` printing a recording exactly as protobuf's own printer
// would, and every output it writes (recordings, stdout, CSV) failing with an error, not
// silently.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "clients/handlog/json/frame_json.hpp"
#include "handd/client.hpp"
#include "recording/session/session_recording.hpp"
#include "tests/clients/scenario_daemon.hpp"

using namespace handd;

namespace {

struct Output {
    int status = -1;
    std::string out;
};

// A shell command's stdout and exit status.
Output runShell(const std::string& command) {
    Output r;
    FILE* p = popen(command.c_str(), "r");
    if (p == nullptr)
        return r;
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0)
        r.out.append(buf, n);
    const int s = pclose(p);
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    return r;
}

Output runHandlog(const std::string& args, bool with_stderr = false) {
    return runShell(std::string(HANDLOG_BIN) + " " + args +
                    (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

// handlog with its stderr to the pipe read here and its stdout to /dev/full.
Output runHandlogToFullStdout(const std::string& args) {
    return runShell(std::string(HANDLOG_BIN) + " " + args + " 2>&1 >/dev/full");
}

std::vector<nlohmann::json> lines(const std::string& text) {
    std::vector<nlohmann::json> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        out.push_back(nlohmann::json::parse(line));
    return out;
}

} // namespace

TEST(HandlogCli, ContentsAskOnlyForWhatIsNamed) {
    handd::testing::ScenarioDaemon daemon("roll-sphere");
    const auto r = runHandlog("--connect " + daemon.tcp() +
                              " --json --every-frame --count 200 --contents sensors,objects");
    ASSERT_EQ(r.status, 0) << runHandlog("--connect " + daemon.tcp() + " --count 1", true).out;
    const auto frames = lines(r.out);
    ASSERT_EQ(frames.size(), 200u);
    std::uint64_t first = std::stoull(frames[0]["seq"].get<std::string>());
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const auto& f = frames[i];
        EXPECT_EQ(std::stoull(f["seq"].get<std::string>()), first + i) << "every frame, in order";
        EXPECT_EQ(f["sensors"].size(), 15u);
        // The sphere in the first frame, then only when it moved (object deltas, minor 8), but
        // for a frame of the scenario starting over (a new scene: COMPLETE).
        if (i == 0)
            EXPECT_EQ(f["objectsScope"], "OBJECTS_SCOPE_COMPLETE");
        else
            EXPECT_NE(f["objectsScope"], "OBJECTS_SCOPE_UNSPECIFIED");
        EXPECT_LE(f["objects"].size(), 1u);
        if (i == 0) {
            EXPECT_EQ(f["objects"].size(), 1u);
        }
        EXPECT_FALSE(f.contains("measured"));
        EXPECT_FALSE(f.contains("corrected"));
        EXPECT_TRUE(f["openxrJoints"].empty());
        EXPECT_TRUE(f.contains("glove")) << "sample ages are always there";
    }
    // --all-objects: the sphere in every frame, from the scene handlog keeps.
    const auto whole = lines(runHandlog("--connect " + daemon.tcp() +
                                        " --json --every-frame --count 200 --contents objects "
                                        "--all-objects")
                                 .out);
    ASSERT_EQ(whole.size(), 200u);
    for (const auto& f : whole) {
        EXPECT_EQ(f["objectsScope"], "OBJECTS_SCOPE_COMPLETE");
        EXPECT_EQ(f["objects"].size(), 1u);
    }
    const auto all = lines(runHandlog("--connect " + daemon.tcp() + " --count 1").out);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_TRUE(all[0].contains("measured"));
    EXPECT_EQ(all[0]["openxrJoints"].size(), 26u);
}

TEST(HandlogCli, UnknownContentIsAUsageError) {
    const auto r = runHandlog("--contents sensors,bogus --count 1", true);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.out.find("bogus"), std::string::npos) << r.out;
}

TEST(HandlogCli, PlayPrintsWhatProtobufsPrinterPrints) {
    const auto r = runHandlog("play " HANDD_TEST_DATA "/roll-sphere.hdr");
    ASSERT_EQ(r.status, 0);
    recording::SessionRecordingReader reader(HANDD_TEST_DATA "/roll-sphere.hdr");
    std::string expected;
    v1::ServerMessage m;
    while (reader.next(m))
        if (m.has_frame())
            expected += handlog::reflectionJson(m.frame()) + "\n";
    EXPECT_EQ(r.out, expected);
}

// Every output handlog writes is checked: a recording to /dev/full or to a file that fills
// (a file-size limit), JSON or CSV to a full stdout, a conversion or a play to /dev/full:
// each exits non-zero naming the file and the error, never 0 with the output cut short.
TEST(HandlogCli, RecordingToAFullDeviceOrFileIsAnError) {
    handd::testing::ScenarioDaemon daemon("roll-sphere");
    const auto full =
        runHandlog("--connect " + daemon.tcp() + " --record /dev/full --count 300", true);
    EXPECT_EQ(full.status, 1) << full.out;
    EXPECT_NE(full.out.find("handlog: /dev/full: write failed: No space left on device"),
              std::string::npos)
        << full.out;
    // A few frames only: the error comes from the close, not from a full buffer.
    const auto few =
        runHandlog("--connect " + daemon.tcp() + " --record /dev/full --count 2", true);
    EXPECT_EQ(few.status, 1) << few.out;
    EXPECT_NE(few.out.find("/dev/full: write failed"), std::string::npos) << few.out;

    const std::string file = ::testing::TempDir() + "handlog_limited.hdr";
    std::remove(file.c_str());
    const Output limited =
        runShell("bash -c 'trap \"\" XFSZ; ulimit -f 16; exec " + std::string(HANDLOG_BIN) +
                 " --connect " + daemon.tcp() + " --record " + file + " --count 2000' 2>&1");
    EXPECT_EQ(limited.status, 1) << limited.out;
    EXPECT_NE(limited.out.find(file + ": write failed: File too large"), std::string::npos)
        << limited.out;
}

TEST(HandlogCli, JsonAndCsvToAFullStdoutAreAnError) {
    handd::testing::ScenarioDaemon daemon("roll-sphere");
    for (const char* format : {"--json", "--csv"}) {
        const auto r =
            runHandlogToFullStdout("--connect " + daemon.tcp() + " " + format + " --count 20");
        EXPECT_EQ(r.status, 1) << format << ": " << r.out;
        EXPECT_NE(r.out.find("handlog: stdout: write failed: No space left on device"),
                  std::string::npos)
            << format << ": " << r.out;
    }
}

TEST(HandlogCli, PlayAndConvertToAFullDeviceAreAnError) {
    const auto play = runHandlogToFullStdout("play " HANDD_TEST_DATA "/roll-sphere.hdr");
    EXPECT_EQ(play.status, 1) << play.out;
    EXPECT_NE(play.out.find("handlog: stdout: write failed: No space left on device"),
              std::string::npos)
        << play.out;
    const auto convert =
        runHandlog("convert " HANDD_TEST_DATA "/roll-sphere.hdr --csv /dev/full", true);
    EXPECT_EQ(convert.status, 1) << convert.out;
    EXPECT_NE(convert.out.find("handlog: /dev/full: write failed: No space left on device"),
              std::string::npos)
        << convert.out;
}

// A scene loaded while handlog logs: the SceneChanged event goes to stderr as a ServerMessage
// line, with the new objects, into the recording too, and `play` prints it again.
TEST(HandlogCli, PrintsAndRecordsASceneChange) {
    const std::string dir = ::testing::TempDir();
    const std::string tag = std::to_string(getpid());
    const std::string sock = dir + "handlog-scene-" + tag + ".sock";
    const std::string err = dir + "handlog-scene-" + tag + ".err";
    const std::string rec = dir + "handlog-scene-" + tag + ".hdr";
    handd::testing::ScenarioDaemon daemon("still-hand", 0, {"--listen", "unix:" + sock});
    const std::string command =
        std::string(HANDLOG_BIN) + " --connect " + daemon.tcp() +
        " --json --every-frame --count 1500 --contents objects --all-objects"
        " --record " +
        rec + " 2>" + err;
    FILE* p = popen(command.c_str(), "r");
    ASSERT_NE(p, nullptr);
    // Its first frame printed: handlog streams the starting scene.
    std::string out;
    char buf[65536];
    ASSERT_NE(std::fgets(buf, sizeof(buf), p), nullptr);
    out += buf;
    client::Client control; // the daemon's uid on its Unix socket: authorised
    client::Options control_only;
    control_only.subscription.set_no_frames(true);
    control.connect("unix:" + sock, control_only);
    v1::Control load;
    auto* box = load.mutable_load_scene()->add_objects();
    box->set_id(31);
    box->mutable_shape()->set_kind(v1::SHAPE_KIND_BOX);
    box->mutable_shape()->mutable_half_extents()->set_x(0.02);
    box->mutable_shape()->mutable_half_extents()->set_y(0.03);
    box->mutable_shape()->mutable_half_extents()->set_z(0.04);
    box->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    ASSERT_TRUE(control.control(load).ok());
    for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof(buf), p)) > 0;)
        out.append(buf, n);
    ASSERT_EQ(pclose(p), 0);

    // The event on stderr: the new box, and the first frame of it.
    std::ifstream err_in(err);
    std::string line;
    std::optional<nlohmann::json> event;
    while (std::getline(err_in, line))
        if (line.find("sceneChanged") != std::string::npos)
            event = nlohmann::json::parse(line)["event"]["sceneChanged"];
    ASSERT_TRUE(event.has_value()) << "no SceneChanged on stderr";
    const auto& objects = (*event)["scene"]["objects"];
    ASSERT_EQ(objects.size(), 1u);
    EXPECT_EQ(objects[0]["id"], 31);
    EXPECT_EQ(objects[0]["shape"]["kind"], "SHAPE_KIND_BOX");
    EXPECT_EQ(objects[0]["shape"]["halfExtents"]["z"], 0.04);
    const std::uint64_t first_seq = std::stoull((*event)["firstSeq"].get<std::string>());
    std::size_t old_frames = 0, new_frames = 0;
    for (const auto& f : lines(out)) {
        const bool is_new = std::stoull(f["seq"].get<std::string>()) >= first_seq;
        EXPECT_EQ(f["objects"][0]["id"], is_new ? 31 : 1) << f.dump();
        ++(is_new ? new_frames : old_frames);
    }
    EXPECT_GT(old_frames, 0u);
    EXPECT_GT(new_frames, 0u) << "handlog stopped before the new scene";

    // Recorded, and printed again by play, among the frames.
    const auto played = runHandlog("play " + rec, true);
    ASSERT_EQ(played.status, 0);
    std::size_t told = 0;
    for (const auto& j : lines(played.out))
        if (j.contains("event") && j["event"].contains("sceneChanged")) {
            EXPECT_EQ(j["event"]["sceneChanged"], *event);
            ++told;
        }
    EXPECT_EQ(told, 1u);
    std::filesystem::remove(err);
    std::filesystem::remove(rec);
}
