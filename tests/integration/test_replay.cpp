// Recorded runs of the real handd: replays match bit for bit; simulated scenarios loop.
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "handd/v1/handd.pb.h"
#include "tests/integration/daemon_process.hpp"

namespace {

// The loop at normal priority: on a host whose cores other tests' real-time loops keep busy, a
// SCHED_FIFO loop of this run could starve its recording's writer past the stop's budget.
const std::string kNoRealtime = " --realtime-priority 0";

int runHandd(const std::string& args, const std::string& log) {
    const int status =
        std::system((std::string(HANDD_BIN) + " " + args + " >" + log + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// Frames of a --record-frames file, wall time cleared: the one field a replay cannot repeat.
std::vector<std::string> frames(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    google::protobuf::io::IstreamInputStream raw(&in);
    google::protobuf::io::CodedInputStream coded(&raw);
    coded.SetTotalBytesLimit(1 << 30);
    std::vector<std::string> out;
    std::uint32_t size = 0;
    while (coded.ReadVarint32(&size)) {
        std::string bytes;
        if (!coded.ReadString(&bytes, static_cast<int>(size)))
            break;
        handd::v1::Frame frame;
        EXPECT_TRUE(frame.ParseFromString(bytes));
        frame.set_tick_wall_ns(0);
        out.push_back(frame.SerializeAsString());
    }
    return out;
}

// Records a live run (`live_args` + --record-input) with its frames, replays the recording
// with its frames, and returns both frame lists. `name` keeps each test's files apart.
struct RecordedRun {
    std::vector<std::string> recorded, replayed;
};

RecordedRun recordAndReplay(const std::string& name, const std::string& live_args) {
    const std::string dir = ::testing::TempDir();
    const std::string rec = dir + name + ".rec";
    const std::string a = dir + name + "_a.frames", b = dir + name + "_b.frames";
    RecordedRun run;
    const int live = runHandd(live_args + " --record-input " + rec + " --record-frames " + a +
                                  " --listen unix:" + dir + name + "_a.sock" + kNoRealtime,
                              dir + name + "_a.log");
    EXPECT_EQ(live, 0) << slurp(dir + name + "_a.log");
    const int replay = runHandd("--glove replay:" + rec + " --tracker replay:" + rec +
                                    " --duration 60 --record-frames " + b +
                                    " --listen unix:" + dir + name + "_b.sock" + kNoRealtime,
                                dir + name + "_b.log");
    EXPECT_EQ(replay, 0) << slurp(dir + name + "_b.log");
    if (live == 0 && replay == 0) {
        run.recorded = frames(a);
        run.replayed = frames(b);
    }
    return run;
}

std::size_t differing(const RecordedRun& run) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < run.recorded.size() && i < run.replayed.size(); ++i)
        n += run.recorded[i] != run.replayed[i];
    return n;
}

} // namespace

TEST(Replay, ReproducesTheRecordedFramesBitForBit) {
    const RecordedRun run =
        recordAndReplay("replay_demo", "--glove sim:demo --tracker sim:demo --duration 1.2");
    const auto& recorded = run.recorded;
    // About a second at 1 kHz; a loaded machine may tick less, never none.
    ASSERT_GT(recorded.size(), 200u);
    ASSERT_EQ(recorded.size(), run.replayed.size());
    EXPECT_EQ(differing(run), 0u);

    // The run was not trivially constant: the measured hand moved during it.
    handd::v1::Frame first, last;
    ASSERT_TRUE(first.ParseFromString(recorded.front()));
    ASSERT_TRUE(last.ParseFromString(recorded.back()));
    EXPECT_NE(first.measured().SerializeAsString(), last.measured().SerializeAsString());
    EXPECT_TRUE(last.glove().valid());
    EXPECT_TRUE(last.tracker().valid());
}

// Objects turned every which way, one of them in the hand's reach (the sphere it rolls): the
// replay takes the recording's starting scene as the run had it, bit for bit. Normalised a
// second time on the way in, 8 of these 12 orientations moved by an ulp or two, and every
// frame differed from the recorded one.
TEST(Replay, ARotatedSceneReplaysBitForBit) {
    const std::string scene = ::testing::TempDir() + "replay_rotated.toml";
    {
        std::ofstream out(scene);
        out << "[[object]]\nid = 1\nshape = \"sphere\"\nradius = 0.04\n"
               "position = [0.0, 0.08, 0.06]\n"
               "orientation = [0.7736641267221909, -0.24606259086056542, -0.439707471814952, "
               "-0.3841280510874978]\n";
        // Unnormalised on purpose: the file's loader normalises them first.
        const double q[11][4] = {
            {-0.35, -0.70, 0.30, -0.86}, {0.07, -0.27, -0.88, 0.015}, {-0.93, -0.13, -0.86, -0.82},
            {0.31, 0.41, 0.59, 0.26},    {0.53, -0.58, 0.97, 0.93},   {0.23, 0.84, -0.62, 0.64},
            {0.33, 0.83, 0.79, -0.50},   {-0.28, 0.41, 0.97, 0.16},   {0.94, -0.39, 0.51, 0.05},
            {-0.74, 0.58, -0.20, 0.97},  {0.44, 0.11, -0.31, 0.29}};
        for (int i = 0; i < 11; ++i)
            out << "[[object]]\nid = " << i + 2
                << "\nshape = \"box\"\nhalf_extents = [0.02, 0.01, 0.03]\nposition = ["
                << 1.0 + 0.1 * i << ", 1.0, 0.0]\norientation = [" << q[i][0] << ", " << q[i][1]
                << ", " << q[i][2] << ", " << q[i][3] << "]\n";
    }
    const RecordedRun run =
        recordAndReplay("replay_rotated", "--glove sim:roll-sphere --tracker sim:roll-sphere "
                                          "--scene " +
                                              scene + " --duration 1.2");
    ASSERT_GT(run.recorded.size(), 200u);
    ASSERT_EQ(run.recorded.size(), run.replayed.size());
    EXPECT_EQ(differing(run), 0u);
}

// A replay's devices are the recording's, on the recording's clock: its status shows them
// streaming, each sample's age taken at the replay's latest tick. (Taken on the wall clock,
// the age was the recording's own age, seconds, and both devices read "not connected".)
TEST(Replay, TheStatusShowsTheReplayedDevicesStreaming) {
    const std::string dir = ::testing::TempDir();
    const std::string rec = dir + "replay_status.rec", sock = dir + "replay_status.sock";
    ASSERT_EQ(runHandd("--glove sim:demo --tracker sim:demo --duration 2 --record-input " + rec +
                           " --listen unix:" + dir + "replay_status_live.sock" + kNoRealtime,
                       dir + "replay_status_live.log"),
              0);
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0)
        handd::testing::execChild({HANDD_BIN, "--glove", "replay:" + rec, "--tracker",
                                   "replay:" + rec, "--listen", "unix:" + sock,
                                   "--realtime-priority", "0"});
    std::string out;
    int status = -1;
    // Mid-replay (the recording is 2 s long): every device streaming and connected.
    for (int i = 0; i < 100; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        out = handd::testing::runCommand(
            std::string(HANDCTL_BIN) + " --connect unix:" + sock + " --json status 2>&1", status);
        if (status == 0 && out.find("DEVICE_STATE_STREAMING") != std::string::npos)
            break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    out = handd::testing::runCommand(
        std::string(HANDCTL_BIN) + " --connect unix:" + sock + " --json status 2>&1", status);
    EXPECT_EQ(handd::testing::stopChild(pid, SIGTERM, 5000) >= 0, true);
    ASSERT_EQ(status, 0) << out;
    handd::v1::ControlReply reply;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(out, &reply).ok()) << out;
    ASSERT_EQ(reply.status().devices_size(), 2) << out;
    for (const auto& d : reply.status().devices()) {
        EXPECT_TRUE(d.connected()) << d.DebugString();
        EXPECT_EQ(d.state(), handd::v1::DEVICE_STATE_STREAMING) << d.DebugString();
        EXPECT_GE(d.last_sample_age_ns(), 0) << d.DebugString();
        EXPECT_LT(d.last_sample_age_ns(), 100'000'000) << d.DebugString(); // 100 and 120 Hz
    }
}

// With the tracker filter on ([tracker] filter, recorded with the parameters), a replay still
// reproduces every frame bit for bit: the filter runs on the recorded samples at their
// recorded stamps, never on the clock.
TEST(Replay, WithTheTrackerFilterOnTheFramesMatchBitForBit) {
    const std::string config = ::testing::TempDir() + "replay_filter.toml";
    std::ofstream(config) << "[tracker]\nfilter = \"one-euro\"\nmin_cutoff = 0.5\nbeta = 5\n";
    const RecordedRun run = recordAndReplay(
        "replay_filter", "--config " + config +
                             " --glove sim:grasp-and-carry --tracker sim:grasp-and-carry"
                             " --duration 2.5");
    // The wrist carries the ball from 1.2 s on.
    ASSERT_GT(run.recorded.size(), 1500u);
    ASSERT_EQ(run.recorded.size(), run.replayed.size());
    EXPECT_EQ(differing(run), 0u);

    // The filter ran, and what it gave is what the model used.
    std::size_t lagging = 0;
    for (const std::string& bytes : run.recorded) {
        handd::v1::Frame f;
        ASSERT_TRUE(f.ParseFromString(bytes));
        if (!f.tracker().valid())
            continue; // before the first tracker sample there is nothing to filter
        ASSERT_TRUE(f.wrist().filter_on());
        EXPECT_EQ(f.measured().world_from_wrist().SerializeAsString(),
                  f.wrist().filtered().SerializeAsString());
        const auto& raw = f.wrist().raw().position();
        const auto& filtered = f.wrist().filtered().position();
        lagging += std::hypot(raw.x() - filtered.x(), raw.y() - filtered.y(),
                              raw.z() - filtered.z()) > 1e-4;
    }
    EXPECT_GT(lagging, 100u) << "the moving wrist's filtered pose trails the raw one";
}

TEST(Replay, MismatchedReplaySpecsAreRefused) {
    const std::string dir = ::testing::TempDir();
    EXPECT_EQ(
        runHandd("--glove replay:" + dir + "x.rec --tracker sim --listen unix:" + dir + "r.sock",
                 dir + "replay_c.log"),
        2);
    EXPECT_NE(slurp(dir + "replay_c.log").find("replay:FILE with the same FILE"),
              std::string::npos);
}

// A recording carries the hand geometry and the calibration it was made with: replayed
// without the files, the frames still match (with the default hand they could not).
TEST(Replay, CarriesItsOwnHandAndCalibration) {
    const std::string dir = ::testing::TempDir();
    const std::string hand = dir + "replay_hand.toml", cal = dir + "replay_cal.toml";
    std::ofstream(hand) << "[finger.index]\nsegments = [0.050, 0.028, 0.022]\n"
                           "[finger.thumb]\nsegments = [0.047, 0.034, 0.029]\n";
    std::ofstream(cal) << "layout = \"cyberglove22\"\ndip_from_pip = 0.5\n";
    const RecordedRun run =
        recordAndReplay("replay_custom", "--glove sim:roll-sphere --tracker sim:roll-sphere "
                                         "--duration 1.0 --hand " +
                                             hand + " --calibration " + cal);
    ASSERT_GT(run.recorded.size(), 100u);
    ASSERT_EQ(run.recorded.size(), run.replayed.size());
    EXPECT_EQ(differing(run), 0u);
}

// A looping scenario starts over with its own scene: the box the first press pushed away
// is back in place for the second (or the finger would press at empty air).
// The rewound scene keeps the friction it runs at: a `handctl set mu_max` made during the
// first pass holds in the second (the rewind gave the objects the config's value again, while
// the status went on saying the one set).
TEST(SimScenario, TheRewoundSceneKeepsTheFrictionSetWhileItRan) {
    const std::string dir = ::testing::TempDir();
    const std::string sock = dir + "rewind_mu.sock", log = dir + "rewind_mu.log";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ::dup2(fd, 2);
        handd::testing::execChild({HANDD_BIN, "--glove", "sim:press-release", "--tracker",
                                   "sim:press-release", "--listen", "unix:" + sock,
                                   "--realtime-priority", "0", "--duration", "7"});
    }
    const auto handctl = [&](const std::string& args, int& status) {
        return handd::testing::runCommand(
            std::string(HANDCTL_BIN) + " --connect unix:" + sock + " " + args + " 2>&1", status);
    };
    int status = -1;
    std::string out;
    for (int i = 0; i < 100 && status != 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        out = handctl("set mu_max 0.8", status);
    }
    ASSERT_EQ(status, 0) << out;
    // The scenario lasts 4 s: after 5 s its scene has been loaded again once.
    std::this_thread::sleep_for(std::chrono::milliseconds(5000));
    out = handctl("--json status", status);
    handd::testing::stopChild(pid, SIGTERM, 5000);
    ASSERT_EQ(status, 0) << out;
    handd::v1::ControlReply reply;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(out, &reply).ok()) << out;
    EXPECT_NE(slurp(log).find("scenario loop 1: scene loaded"), std::string::npos) << slurp(log);
    ASSERT_GT(reply.status().scene().objects_size(), 0) << out;
    for (const auto& o : reply.status().scene().objects())
        EXPECT_DOUBLE_EQ(o.mu_max(), 0.8) << o.DebugString();
}

TEST(SimScenario, LoopsWithItsSceneRewound) {
    const std::string dir = ::testing::TempDir();
    const std::string a = dir + "loop.frames";
    ASSERT_EQ(runHandd("--glove sim:press-release --tracker sim:press-release --duration 5.0"
                       " --record-frames " +
                           a + " --listen unix:" + dir + "loop.sock" + kNoRealtime,
                       dir + "loop.log"),
              0)
        << slurp(dir + "loop.log");
    // Box position by model time (the scenario lasts 4 s; the press starts after ~0.8 s): the
    // first or the last frame of a window, wide enough that a loop starved on a loaded host,
    // which skips the ticks it missed, still has frames in each.
    auto at = [&](double t0, double t1, bool last, handd::v1::Vec3& out) {
        bool found = false;
        for (const std::string& bytes : frames(a)) {
            handd::v1::Frame f;
            f.ParseFromString(bytes);
            if (f.time_s() >= t0 && f.time_s() < t1 && f.objects_size() == 1) {
                out = f.objects(0).world_from_object().position();
                found = true;
                if (!last)
                    return true;
            }
        }
        return found;
    };
    handd::v1::Vec3 start, pressed, again;
    ASSERT_TRUE(at(0.05, 0.6, false, start));
    ASSERT_TRUE(at(3.0, 4.0, true, pressed)); // the end of the first pass
    // The second pass before its press: the last frame before 4.7 s, since the rewind (a
    // control from the main thread, a little after 4 s) can come late on a loaded host.
    ASSERT_TRUE(at(4.3, 4.7, true, again));
    const auto gap = [](const handd::v1::Vec3& p, const handd::v1::Vec3& q) {
        return std::hypot(p.x() - q.x(), p.y() - q.y(), p.z() - q.z());
    };
    EXPECT_GT(gap(start, pressed), 0.005);
    EXPECT_EQ(gap(start, again), 0.0);
}
