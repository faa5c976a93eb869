// A one-hand run recorded before two hands (protocol minor 8, handd at ef6a2af) replayed through
// today's handd: its frames, in the frame dump and to a client of protocol minor 4 over a real
// socket, are the frames of the recorded run, field by field, the corrected posture within a
// tolerance (tests/data/one-hand-minor8.*).
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "daemon_process.hpp"
#include "frame_analysis.hpp"
#include "handd/client.hpp"
#include "tests/client_seam/client_seam.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

// The loop at normal priority: on a host whose cores other tests' real-time loops keep busy, a
// SCHED_FIFO loop of this run could starve its recording's writer past the stop's budget.
const std::string kNoRealtime = " --realtime-priority 0";

const std::string kData = std::string(HANDD_SOURCE_DIR) + "/tests/data/";

// The frames of a --record-frames dump, by seq.
std::map<std::uint64_t, v1::Frame> readFrames(const std::string& path) {
    std::map<std::uint64_t, v1::Frame> out;
    for (auto& f : handd::testing::readFrames(path))
        out[f.seq()] = std::move(f);
    return out;
}

// The posture correction's root finds became closed-form after the recording (docs/model-hand.md,
// "Root finds"): they end 5 um clear of the object, where the refinement of then ended anywhere
// from 0 to 10 um clear. What the corrected posture shows moves a little (its joints by up to
// some 1e-3 rad, its bones and the sensors' displayed centres by some 20 um); nothing else does.
constexpr double kAngleTolerance = 2e-3;    // rad, and a quaternion's components
constexpr double kPositionTolerance = 1e-4; // m

void expectNear(const v1::Vec3& was, const v1::Vec3& now, const std::string& what) {
    EXPECT_NEAR(was.x(), now.x(), kPositionTolerance) << what;
    EXPECT_NEAR(was.y(), now.y(), kPositionTolerance) << what;
    EXPECT_NEAR(was.z(), now.z(), kPositionTolerance) << what;
}

void expectNear(const v1::Pose& was, const v1::Pose& now, const std::string& what) {
    expectNear(was.position(), now.position(), what);
    const auto& a = was.orientation();
    const auto& b = now.orientation();
    EXPECT_NEAR(a.w(), b.w(), kAngleTolerance) << what;
    EXPECT_NEAR(a.x(), b.x(), kAngleTolerance) << what;
    EXPECT_NEAR(a.y(), b.y(), kAngleTolerance) << what;
    EXPECT_NEAR(a.z(), b.z(), kAngleTolerance) << what;
}

// What the corrected posture shows, within the tolerances.
void expectNearPosture(const v1::Frame& was, const v1::Frame& now) {
    const std::string seq = "seq " + std::to_string(was.seq());
    ASSERT_EQ(was.corrected().joint_angles_size(), now.corrected().joint_angles_size()) << seq;
    for (int j = 0; j < was.corrected().joint_angles_size(); ++j)
        EXPECT_NEAR(was.corrected().joint_angles(j), now.corrected().joint_angles(j),
                    kAngleTolerance)
            << seq << " joint " << j;
    expectNear(was.corrected().world_from_wrist(), now.corrected().world_from_wrist(), seq);
    ASSERT_EQ(was.corrected().bones_size(), now.corrected().bones_size()) << seq;
    for (int b = 0; b < was.corrected().bones_size(); ++b)
        expectNear(was.corrected().bones(b), now.corrected().bones(b), seq + " bone");
    ASSERT_EQ(was.openxr_joints_size(), now.openxr_joints_size()) << seq;
    for (int j = 0; j < was.openxr_joints_size(); ++j) {
        expectNear(was.openxr_joints(j).pose(), now.openxr_joints(j).pose(), seq + " joint");
        EXPECT_EQ(was.openxr_joints(j).radius(), now.openxr_joints(j).radius()) << seq;
    }
    ASSERT_EQ(was.sensors_size(), now.sensors_size()) << seq;
    for (int s = 0; s < was.sensors_size(); ++s)
        expectNear(was.sensors(s).displayed_centre(), now.sensors(s).displayed_centre(),
                   seq + " displayed centre");
}

// Field by field, the wall clock (the one thing a replay cannot repeat) aside, and the
// corrected posture within its tolerances; every field that differs is named.
void expectSameFrame(const v1::Frame& was, const v1::Frame& now) {
    google::protobuf::util::MessageDifferencer differ;
    differ.IgnoreField(v1::Frame::descriptor()->FindFieldByName("tick_wall_ns"));
    std::string report;
    differ.ReportDifferencesToString(&report);
    EXPECT_TRUE(differ.Compare(handd::testing::withoutCorrectedPosture(was),
                               handd::testing::withoutCorrectedPosture(now)))
        << "seq " << was.seq() << ":\n"
        << report;
    // The palm and metacarpal joints as they were made when the frames were recorded.
    expectNearPosture(was, handd::testing::withOpenXrJointsOfBefore(now));
    EXPECT_EQ(now.hands_size(), 0) << "a one-hand daemon's frames carry no hands";
    EXPECT_TRUE(now.GetReflection()->GetUnknownFields(now).empty());
}

} // namespace

TEST(OldRecording, ReplaysIntoTheRecordedFramesBitForBit) {
    const auto was = readFrames(kData + "one-hand-minor8.frames");
    ASSERT_EQ(was.size(), 60u) << "every 25th frame of 1.5 s";
    const std::string dump = ::testing::TempDir() + "old_recording.frames";
    const std::string rec = kData + "one-hand-minor8.rec";
    int status = 0;
    handd::testing::runCommand(std::string(HANDD_BIN) + " --glove replay:" + rec +
                                   " --tracker replay:" + rec + " --record-frames " + dump +
                                   " --listen unix:" + ::testing::TempDir() + "old_recording.sock" +
                                   kNoRealtime + " 2>&1",
                               status);
    ASSERT_EQ(status, 0);
    const auto now = readFrames(dump);
    int compared = 0, grasped = 0, moved = 0;
    for (const auto& [seq, frame] : was) {
        const auto it = now.find(seq);
        ASSERT_NE(it, now.end()) << seq;
        expectSameFrame(frame, it->second);
        // Bit for bit, too, the corrected posture aside: the bytes a minor-8 client was sent.
        v1::Frame a = handd::testing::withoutCorrectedPosture(frame),
                  b = handd::testing::withoutCorrectedPosture(it->second);
        a.clear_tick_wall_ns();
        b.clear_tick_wall_ns();
        EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString()) << seq;
        moved += !google::protobuf::util::MessageDifferencer::Equals(frame.corrected(),
                                                                     it->second.corrected());
        ++compared;
        grasped +=
            frame.objects_size() > 0 && frame.objects(0).grasp() == v1::GRASP_STATE_SECURE_GRASP;
    }
    EXPECT_EQ(compared, 60);
    EXPECT_GT(grasped, 10) << "the recording reaches a secure grasp";
    std::printf("%d of %d frames with the corrected posture moved within the tolerances\n", moved,
                compared);
}

// The same replay to a client that says protocol minor 4 (every object in every frame), over
// the daemon's socket: every recorded frame it receives decodes to the recorded values.
TEST(OldRecording, AMinor4ClientDecodesTheRecordedValues) {
    const auto was = readFrames(kData + "one-hand-minor8.frames");
    const std::string rec = kData + "one-hand-minor8.rec";
    handd::testing::DaemonProcess daemon(
        {"--glove", "replay:" + rec, "--tracker", "replay:" + rec});
    client::Client c;
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    handd::testing::connectAsMinor(c, daemon.unix(), 4, o);
    EXPECT_EQ(c.welcome().hands_size(), 0);
    int compared = 0;
    v1::ServerMessage m;
    std::uint64_t first = 0, last = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> dropped; // told by FramesDropped
    while (c.next(m, 3000ms)) {
        if (m.has_goodbye())
            break;
        if (m.has_event() && m.event().has_frames_dropped())
            dropped.emplace_back(m.event().frames_dropped().first_seq(),
                                 m.event().frames_dropped().last_seq());
        if (!m.has_frame())
            continue;
        first = first == 0 ? m.frame().seq() : first;
        last = m.frame().seq();
        const auto it = was.find(m.frame().seq());
        if (it == was.end())
            continue;
        expectSameFrame(it->second, m.frame());
        ++compared;
    }
    ASSERT_TRUE(c.goodbye().has_value()) << "the daemon said Goodbye at the replay's end";
    EXPECT_EQ(c.goodbye()->reason(), v1::GOODBYE_REASON_SHUTDOWN);
    EXPECT_GE(last, 1500u) << "the client read to the recording's end";
    // Every recorded frame from the client's first one on (when it connected depends on the
    // host), but those the daemon said it dropped.
    int owed = 0;
    for (const auto& recorded : was) {
        const std::uint64_t seq = recorded.first;
        const bool told = std::any_of(dropped.begin(), dropped.end(), [seq](const auto& d) {
            return seq >= d.first && seq <= d.second;
        });
        owed += seq >= first && !told;
    }
    EXPECT_EQ(compared, owed);
    EXPECT_GE(compared, 10) << "the frames after the client connected";
}
