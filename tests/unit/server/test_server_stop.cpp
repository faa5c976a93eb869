// The daemon stopping: an EVERY_FRAME client gets every frame it was owed before Goodbye, and
// one that takes nothing does not hold the stop past its bound.
// links: handd_server handd_client handd_wire
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"
#include "tests/unit/server/fake_hooks.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

constexpr int kFrames = 100;

// ~32 KB frames, and a 64 KiB send buffer: a client that does not read holds a few in the
// kernels, and the server queues the rest.
server::ServerConfig smallBuffers() {
    server::ServerConfig config;
    config.listen = {wire::Endpoint::tcp("127.0.0.1", 0)};
    config.send_buffer_bytes = 64 * 1024;
    return config;
}

std::shared_ptr<v1::Frame> frame(std::uint64_t seq) {
    auto f = std::make_shared<v1::Frame>();
    f->set_seq(seq);
    f->set_tick_monotonic_ns(std::chrono::steady_clock::now().time_since_epoch().count());
    f->mutable_measured()->mutable_joint_angles()->Resize(4000, 0.5);
    return f;
}

client::Options everyFrame() {
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    return o;
}

// Waits until the server has queued what it was given (its counter of frames published is
// the loop's; the io thread is given a moment by the frames' pace).
void publishAll(server::Server& s) {
    for (int i = 1; i <= kFrames; ++i) {
        s.publish(frame(static_cast<std::uint64_t>(i)));
        std::this_thread::sleep_for(1ms);
    }
}

} // namespace

TEST(ServerStop, AnEveryFrameClientGetsItsQueuedFramesBeforeGoodbye) {
    server::Server s(smallBuffers(), handd::testing::minimalHooks());
    s.start();
    client::Client c;
    c.connect(s.boundEndpoints()[0].toString(), everyFrame());
    publishAll(s); // not read meanwhile: most wait in the server's queue
    std::thread stopper([&] { s.stop(); });

    std::vector<std::uint64_t> seqs;
    int dropped_reports = 0;
    v1::ServerMessage m;
    while (c.next(m, 5000ms)) {
        if (m.has_frame())
            seqs.push_back(m.frame().seq());
        dropped_reports += m.has_event() && m.event().has_frames_dropped() ? 1 : 0;
    }
    stopper.join();
    ASSERT_TRUE(c.goodbye().has_value());
    EXPECT_EQ(c.goodbye()->reason(), v1::GOODBYE_REASON_SHUTDOWN);
    EXPECT_EQ(dropped_reports, 0);
    ASSERT_EQ(seqs.size(), static_cast<std::size_t>(kFrames)) << "the tail was lost at stop";
    for (int i = 0; i < kFrames; ++i)
        EXPECT_EQ(seqs[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i + 1));
}

// A logger that reads nothing more: the stop waits for it only while frames leave (0.5 s
// without one), then closes it.
TEST(ServerStop, AClientThatTakesNothingDoesNotHoldTheStop) {
    server::Server s(smallBuffers(), handd::testing::minimalHooks());
    s.start();
    client::Client stuck;
    stuck.connect(s.boundEndpoints()[0].toString(), everyFrame());
    publishAll(s);
    const auto start = std::chrono::steady_clock::now();
    s.stop();
    const auto took = std::chrono::steady_clock::now() - start;
    // The bound is what is checked, not a speed: it cannot end before half a second still.
    EXPECT_GE(took, 500ms);
    EXPECT_LT(took, 30s) << "bounded, not waiting for the reader";
    // What it got: some frames in order, then the connection closed without the tail.
    std::vector<std::uint64_t> seqs;
    v1::ServerMessage m;
    while (stuck.next(m, 2000ms))
        if (m.has_frame())
            seqs.push_back(m.frame().seq());
    EXPECT_LT(seqs.size(), static_cast<std::size_t>(kFrames));
    for (std::size_t i = 1; i < seqs.size(); ++i)
        EXPECT_EQ(seqs[i], seqs[i - 1] + 1);
}
