// The recorders on failing files: /dev/full counts every record lost and names the error;
// a stalled FIFO lets stop() return at its deadline, counting what it could not write.
// links: handd_runtime
#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <string>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "daemon/runtime/frame_recorder.hpp"
#include "daemon/runtime/input_recorder.hpp"

using namespace handd;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

recording::InputRecordingHeader header() {
    recording::InputRecordingHeader h;
    h.glove_spec = "sim:demo";
    h.glove_layout = "cyberglove22";
    h.channel_count = 22;
    h.tracker_spec = "sim:demo";
    h.tick_rate_hz = 1000.0;
    return h;
}

recording::TickRecord tick(std::uint64_t n) {
    return {n, static_cast<double>(n) * 1e-3, static_cast<std::int64_t>(n) * 1'000'000, n, n};
}

} // namespace

// The run's start records come right after the header, before any sample, however soon the
// devices deliver: docs/recording.md's order. (Queued beside the samples, as before, the
// writer took a sample first in 2 of 25 real runs: a pass writes the device queues before the
// loop's items.)
TEST(Recorders, TheStartRecordsPrecedeEverySample) {
    const std::string path = ::testing::TempDir() + "recorders_start.rec";
    const recording::InputRecordingHeader h = header();
    {
        runtime::InputRecorder recorder(
            path, h,
            {{recording::RecordType::Scene, "scene"}, {recording::RecordType::Params, "params"}});
        drivers::GloveSample g;
        g.channel_count = 22;
        for (std::uint64_t i = 1; i <= 200; ++i) {
            g.seq = i;
            recorder.glove(0, g);
        }
        recorder.stop();
        EXPECT_EQ(recorder.drops(), 0u);
    }
    std::ifstream in(path, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const std::string start = recording::encodeHeader(h) +
                              recording::encodeRecord(recording::RecordType::Scene, "scene") +
                              recording::encodeRecord(recording::RecordType::Params, "params");
    ASSERT_GT(bytes.size(), start.size());
    EXPECT_EQ(bytes.substr(0, start.size()), start);
    drivers::GloveSample first;
    first.seq = 1;
    first.channel_count = 22;
    const std::string glove =
        recording::encodeRecord(recording::RecordType::Glove, recording::encodeGlove(first));
    EXPECT_EQ(bytes.substr(start.size(), glove.size()), glove) << "the first sample next";
}

TEST(Recorders, InputToDevFullLosesEveryRecordCountedAndSaysEnospc) {
    runtime::InputRecorder recorder("/dev/full", header());
    for (std::uint64_t i = 1; i <= 3000; ++i)
        recorder.tick(tick(i));
    recorder.stop();
    EXPECT_EQ(recorder.sink().state(), recording::SinkState::Failed);
    EXPECT_EQ(recorder.sink().error(), ENOSPC);
    EXPECT_EQ(recorder.written(), 0u);
    EXPECT_EQ(recorder.drops(), 3001u) << "the header and every tick";
    EXPECT_NE(recorder.report().problem.find("/dev/full: write failed"), std::string::npos)
        << recorder.report().problem;
    EXPECT_NE(recorder.report().problem.find("(ENOSPC)"), std::string::npos);
}

TEST(Recorders, FramesToDevFullLoseEveryFrameCounted) {
    runtime::FrameRecorder recorder("/dev/full");
    auto frame = std::make_shared<v1::Frame>();
    frame->set_seq(1);
    for (int i = 0; i < 2000; ++i)
        recorder.push(frame);
    recorder.stop();
    EXPECT_EQ(recorder.sink().state(), recording::SinkState::Failed);
    EXPECT_EQ(recorder.drops(), 2000u);
    EXPECT_FALSE(recorder.report().problem.empty());
}

// The FIFO's reader never reads. stop() must return once its budget is spent (not assert
// how fast: the machine is shared), with every record either written or counted lost.
TEST(Recorders, AStalledFifoLetsTheStopReturnAndCountsWhatWasNotWritten) {
    std::signal(SIGPIPE, SIG_IGN);
    const std::string fifo = ::testing::TempDir() + "recorders_stalled.fifo";
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(reader, 0);
    {
        runtime::InputRecorder recorder(fifo, header());
        constexpr std::uint64_t kTicks = 6000; // 300 kB: more than the pipe and the buffer
        for (std::uint64_t i = 1; i <= kTicks; ++i)
            recorder.tick(tick(i));
        recorder.requestStop(Clock::now() + 300ms);
        recorder.stop();
        EXPECT_GT(recorder.drops(), 0u);
        EXPECT_EQ(recorder.written() + recorder.drops(), kTicks + 1) << "nothing uncounted";
        EXPECT_NE(recorder.report().problem.find("could not be written"), std::string::npos)
            << recorder.report().problem;
    }
    ::close(reader);
    ::unlink(fifo.c_str());
}
