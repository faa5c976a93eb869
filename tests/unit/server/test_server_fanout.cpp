// The fan-out decides before it works: a frame is encoded only for sessions it is due to,
// once for every shard; and a frame held for a LATEST session goes even when no tick follows.
// Over real sockets against a publisher thread at 1 kHz.
// links: handd_server handd_client handd_wire
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"
#include "tests/unit/server/fake_hooks.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

#ifdef HANDD_SANITIZER_SLOWDOWN
constexpr int kSlowdown = HANDD_SANITIZER_SLOWDOWN;
#else
constexpr int kSlowdown = 1;
#endif

server::DaemonHooks hooks() {
    return handd::testing::minimalHooks();
}

// One io thread or two (the sessions spread over both).
class FanOutTest : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        server::ServerConfig config;
        config.listen = {wire::Endpoint::tcp("127.0.0.1", 0)};
        config.io_threads = GetParam();
        server_ = std::make_unique<server::Server>(config, hooks());
        server_->start();
        endpoint_ = server_->boundEndpoints()[0].toString();
        publisher_ = std::thread([this] {
            for (std::uint64_t seq = 1; !stop_; ++seq) {
                if (paused_) {
                    --seq;
                    std::this_thread::sleep_for(1ms);
                    continue;
                }
                auto f = std::make_shared<v1::Frame>();
                f->set_seq(seq);
                f->set_tick_monotonic_ns(
                    std::chrono::steady_clock::now().time_since_epoch().count());
                for (int i = 0; i < 15; ++i)
                    f->add_sensors()->set_index(i);
                f->add_objects()->set_id(7);
                server_->publish(std::move(f));
                published_ = seq;
                std::this_thread::sleep_for(1ms * kSlowdown);
            }
        });
    }
    void TearDown() override {
        stop_ = true;
        publisher_.join();
        server_->stop();
    }
    std::size_t frames(client::Client& c, int n) {
        std::size_t got = 0;
        v1::ServerMessage m;
        while (static_cast<int>(got) < n && c.next(m, 2000ms))
            got += m.has_frame() ? 1 : 0;
        return got;
    }

    std::unique_ptr<server::Server> server_;
    std::string endpoint_;
    std::thread publisher_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> paused_{false};         // the daemon paused: no tick
    std::atomic<std::uint64_t> published_{0}; // the newest seq published
};

} // namespace

// Deltas of the server's counters over a stretch of a test.
struct Counts {
    std::uint64_t published = 0, encoded = 0, sent = 0, skipped = 0;
};
Counts operator-(const server::ServerStats& b, const server::ServerStats& a) {
    return {b.frames_published - a.frames_published, b.frames_encoded - a.frames_encoded,
            b.frames_sent - a.frames_sent, b.frames_skipped - a.frames_skipped};
}

// A renderer at 20 Hz on a 1 kHz publisher: one encoding per frame it is sent, not one per
// frame published (the frames it is not due are never encoded).
TEST_P(FanOutTest, ALatestSessionAtADisplayRateCostsAnEncodingOnlyWhenDue) {
    client::Client c;
    client::Options o;
    o.max_rate_hz = 20;
    c.connect(endpoint_, o);
    ASSERT_EQ(frames(c, 2), 2u);
    const auto before = server_->stats();
    ASSERT_EQ(frames(c, 10), 10u); // half a second
    const Counts d = server_->stats() - before;
    EXPECT_GE(d.sent, 9u);
    EXPECT_LE(d.encoded, d.sent + 2) << d.encoded << " encodings, " << d.sent << " sent";
    EXPECT_GT(d.published, 3 * d.encoded) << d.published << " published";
}

// Two loggers, one on each shard when there are two: every frame is encoded once, whichever
// shard needs it first, not once per shard. Both get every frame, so twice as many frames
// are sent as encoded (less what the shard behind has yet to send).
TEST_P(FanOutTest, EveryShardTakesTheSameEncodingOfAFrame) {
    client::Client a, b;
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    a.connect(endpoint_, o);
    b.connect(endpoint_, o);
    ASSERT_EQ(frames(a, 1), 1u);
    ASSERT_EQ(frames(b, 1), 1u);
    const auto before = server_->stats();
    for (int i = 0; i < 200; ++i) {
        ASSERT_EQ(frames(a, 1), 1u);
        ASSERT_EQ(frames(b, 1), 1u);
    }
    const Counts d = server_->stats() - before;
    EXPECT_GE(d.sent, 300u);
    EXPECT_LT(d.encoded * 10, d.sent * 7) << d.encoded << " encodings, " << d.sent << " sent";
    EXPECT_GT(d.encoded * 10, d.sent * 3);
}

// Contents subsets: the whole frame (one client asks it) and the subset cut from it, so one
// encoding per frame sent.
TEST_P(FanOutTest, ASubsetIsCutFromTheOneWholeEncoding) {
    client::Client whole, objects;
    client::Options all, some;
    all.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    some.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    some.subscription.add_contents(v1::CONTENT_OBJECTS);
    whole.connect(endpoint_, all);
    objects.connect(endpoint_, some);
    ASSERT_EQ(frames(whole, 1), 1u);
    v1::ServerMessage m;
    while (objects.next(m, 2000ms) && !m.has_frame()) {
    }
    ASSERT_TRUE(m.has_frame());
    EXPECT_EQ(m.frame().objects_size(), 1);
    EXPECT_EQ(m.frame().sensors_size(), 0);
    const auto before = server_->stats();
    for (int i = 0; i < 100; ++i) {
        ASSERT_EQ(frames(whole, 1), 1u);
        ASSERT_EQ(frames(objects, 1), 1u);
    }
    const Counts d = server_->stats() - before;
    EXPECT_GE(d.sent, 150u);
    EXPECT_LT(d.encoded * 10, d.sent * 13) << d.encoded << " encodings, " << d.sent << " sent";
    EXPECT_GT(d.encoded * 10, d.sent * 7);
}

// The daemon stops ticking while a renderer at 5 Hz holds a frame it was not yet due: the
// server looks at it again without a tick and sends it once due by the clock, so the
// renderer ends on the last frame there is, not on an older one.
TEST_P(FanOutTest, AHeldFrameGoesWhenNoTickFollows) {
    client::Client c;
    client::Options o;
    o.max_rate_hz = 5;
    c.connect(endpoint_, o);
    ASSERT_EQ(frames(c, 2), 2u);
    // A frame was just sent: let some more be published, not due, before the pause.
    std::this_thread::sleep_for(50ms);
    paused_ = true;
    std::this_thread::sleep_for(20ms * kSlowdown); // the publisher has seen it
    const std::uint64_t last = published_;
    std::uint64_t newest = 0;
    v1::ServerMessage m;
    while (newest < last && c.next(m, 1000ms * kSlowdown))
        if (m.has_frame())
            newest = m.frame().seq();
    EXPECT_EQ(newest, last) << "the last frame published was never sent";
}

// No session streaming: the io threads are not woken for frames at all. Then loggers that
// connect are owed every frame from their Welcome on: none is skipped after the mark (no
// FramesDropped, no gap), while an io thread without a logger still skips them all.
TEST_P(FanOutTest, IoThreadsAreWokenOnlyForFramesTheirSessionsWant) {
    const auto before = server_->stats();
    // 150 frames published, however long a loaded host takes to publish them.
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while ((server_->stats() - before).published < 150 &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(10ms);
    const Counts idle = server_->stats() - before;
    const auto shards = static_cast<std::uint64_t>(GetParam());
    ASSERT_GE(idle.published, 150u) << "the publisher stood still";
    EXPECT_GE(idle.skipped + 2 * shards, idle.published * shards);
    EXPECT_EQ(idle.encoded, 0u);
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    for (int round = 0; round < 5; ++round) {
        SCOPED_TRACE(round);
        client::Client logger;
        logger.connect(endpoint_, o);
        const auto start = server_->stats();
        std::uint64_t last = 0;
        v1::ServerMessage m;
        for (int got = 0; got < 100 && logger.next(m, 2000ms);) {
            ASSERT_FALSE(m.has_event() && m.event().has_frames_dropped()) << "after " << got;
            if (!m.has_frame())
                continue;
            if (last != 0) {
                ASSERT_EQ(m.frame().seq(), last + 1);
            }
            last = m.frame().seq();
            ++got;
        }
        ASSERT_NE(last, 0u);
        const Counts d = server_->stats() - start;
        // The logger's io thread skips none (a few before its Welcome); any other, all.
        EXPECT_LE(d.skipped, d.published * (shards - 1) + 5);
    }
}

// One renderer at 20 Hz: its io thread is woken for about the frames it sends, not for
// every tick (the 60 Hz viewer on a 1 kHz daemon, at a third of the rate).
TEST_P(FanOutTest, ADisplayRateViewerWakesItsIoThreadOnlyWhenDue) {
    client::Client c;
    client::Options o;
    o.max_rate_hz = 20;
    c.connect(endpoint_, o);
    ASSERT_EQ(frames(c, 2), 2u);
    const auto before = server_->stats();
    ASSERT_EQ(frames(c, 10), 10u);
    const Counts d = server_->stats() - before;
    const auto shards = static_cast<std::uint64_t>(GetParam());
    // Of its own io thread's frames, all but about one per frame sent are skipped.
    EXPECT_GE(d.skipped + 3 * d.sent, d.published * shards)
        << d.skipped << " skipped, " << d.sent << " sent, " << d.published << " published";
}

std::string shardsName(const ::testing::TestParamInfo<int>& p) {
    return std::to_string(p.param) + "shards";
}
INSTANTIATE_TEST_SUITE_P(Shards, FanOutTest, ::testing::Values(1, 2), shardsName);
