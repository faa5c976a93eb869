// Hostile and broken files against the real daemon: absurd hand limits, too many objects,
// recordings declaring a 4 GiB block or NaN hand limits (exit 2 naming file and key), and a
// recording cut by SIGKILL still replaying up to its last complete record.
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"

using namespace handd::testing;
using namespace std::chrono_literals;

namespace {

struct Outcome {
    int exit_code = -1;
    std::string output;
};

Outcome runHandd(const std::string& args) {
    int status = 0;
    Outcome o;
    o.output = runCommand(std::string(HANDD_BIN) + " " + args + " 2>&1", status);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return o;
}

std::string temp(const std::string& name) {
    return ::testing::TempDir() + name;
}

std::string listen(const std::string& name) {
    return "--listen unix:" + temp(name + ".sock");
}

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void writeAll(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

std::uint32_t le32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

// A short real recording (docs/recording.md: magic, version, header block, then records of a
// type byte and a 4-byte length).
std::string makeRecording(const std::string& name) {
    const std::string path = temp(name);
    const Outcome run =
        runHandd("--duration 0.3 --rate 200 --record-input " + path + " " + listen(name));
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return path;
}

// The offset of the first record of `type`'s payload, or 0.
std::size_t payloadOf(const std::string& bytes, std::uint8_t type) {
    std::size_t at = 14 + le32(bytes, 10);
    while (at + 5 <= bytes.size()) {
        const std::uint32_t size = le32(bytes, at + 1);
        if (static_cast<std::uint8_t>(bytes[at]) == type)
            return at + 5;
        at += 5 + size;
    }
    return 0;
}

std::string replay(const std::string& path) {
    return "--glove replay:" + path + " --tracker replay:" + path;
}

} // namespace

TEST(HostileFiles, AbsurdHandLimitsAreRefusedNamingFileAndKey) {
    const std::string hand = temp("absurd_hand.toml");
    std::ofstream(hand) << "[finger.index]\nflex1 = [-1e300, 1e300]\n";
    const Outcome run = runHandd("--hand " + hand + " --duration 5 " + listen("absurd_hand"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(hand + ": finger.index.flex1"), std::string::npos) << run.output;
}

TEST(HostileFiles, AScenePastTheMaximumIsRefused) {
    const std::string scene = temp("scene20000.toml");
    std::ofstream out(scene);
    for (int i = 0; i < 20000; ++i)
        out << "[[object]]\nid = " << i << "\nshape = \"sphere\"\nradius = 0.01\nposition = ["
            << (i % 128) * 0.01 << ", " << (i / 128) * 0.01 << ", 1.0]\n";
    out.close();
    const Outcome run = runHandd("--scene " + scene + " --duration 5 " + listen("scene20000"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("at most 16384 objects (got 20000)"), std::string::npos)
        << run.output;
}

TEST(HostileFiles, ARecordingDeclaringA4GiBBlockIsAClearError) {
    const std::string path = makeRecording("rec4g.handdrec");
    std::string bytes = readAll(path);
    bytes += std::string("\x01\xff\xff\xff\xff", 5) + std::string(64, '\0');
    writeAll(path, bytes);
    const Outcome run = runHandd(replay(path) + " --duration 5 " + listen("rec4g"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(path + ": record at offset"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("declares 4294967295 bytes"), std::string::npos) << run.output;
}

TEST(HostileFiles, ARecordingWithNaNHandLimitsIsRefusedNamingTheKey) {
    const std::string path = makeRecording("recnan.handdrec");
    std::string bytes = readAll(path);
    const std::size_t hand = payloadOf(bytes, 7); // RecordType::Hand
    ASSERT_GT(hand, 0u);
    // Finger 0: pose (7 doubles), segments (3), then the limits: abduction's lower bound.
    const double nan = std::nan("");
    std::memcpy(bytes.data() + hand + 10 * 8, &nan, 8);
    writeAll(path, bytes);
    const Outcome run = runHandd(replay(path) + " --duration 5 " + listen("recnan"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("hand record"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("finger.thumb.abduction"), std::string::npos) << run.output;
}

// The recorder writes whole records; a SIGKILL leaves at most the last one cut, and the
// recording replays up to it.
TEST(HostileFiles, ARecordingCutBySigkillReplaysUpToItsLastCompleteRecord) {
    const std::string path = temp("killed.handdrec");
    DaemonProcess d({"--record-input", path});
    std::this_thread::sleep_for(1500ms);
    kill(d.pid(), SIGKILL);
    std::this_thread::sleep_for(300ms);
    const std::string bytes = readAll(path);
    ASSERT_GT(bytes.size(), 1000u);
    const Outcome run = runHandd(replay(path) + " --duration 30 --status " + listen("killed"));
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("replay finished"), std::string::npos) << run.output;
}
