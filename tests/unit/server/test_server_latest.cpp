// LATEST delivery through the real server: conflation for a slow reader, the newest frame after
// a pause, paced LATEST (FrameRead), max_rate_hz, and the client library's defaults for them.
// links: handd_server handd_client handd_wire
// shards: 2
#include "tests/unit/server/server_fixture.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;

TEST_P(ServerTest, LatestDeliveryConflatesForASlowReader) {
    client::Client c;
    c.connect(tcp_);
    std::this_thread::sleep_for(1500ms); // ~1500 frames published while not reading
    auto f = frames(c, 2);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_GT(server_->stats().frames_conflated, 0u);
}

// A LATEST reader that stops reading for 200 ms reads first what the kernel held when it
// stopped (one frame on the Unix socket, what TCP had moved into its receive buffer over TCP,
// of which the library returns the newest); the next is the newest frame, not the one after
// it: nothing queued behind. Meanwhile a logger reading in another thread misses nothing.
TEST_P(ServerTest, LatestReaderAfterAPauseGetsTheNewestFrame) {
    std::atomic<bool> logging{true};
    std::uint64_t logger_gaps = 0, logger_frames = 0;
    client::Client logger;
    logger.connect(tcp_, everyFrame());
    std::jthread logger_thread([&] {
        std::uint64_t last = 0;
        v1::ServerMessage m;
        while (logging && logger.next(m, 2000ms))
            if (m.has_frame()) {
                if (last != 0 && m.frame().seq() != last + 1)
                    logger_gaps += m.frame().seq() - last - 1;
                last = m.frame().seq();
                ++logger_frames;
            }
    });
    struct StopLogger { // also when an ASSERT leaves early
        std::atomic<bool>& flag;
        ~StopLogger() { flag = false; }
    } stop_logger{logging};
    for (const std::string& endpoint : {tcp_, "unix:" + sock_}) {
        SCOPED_TRACE(endpoint);
        client::Client c;
        client::Options o;
        o.max_rate_hz = 0; // every tick
        // On the Unix socket the server's bound alone; over TCP with the library's
        // conflation of what its receive buffer got before the pause.
        o.conflate_latest = endpoint.starts_with("tcp");
        c.connect(endpoint, o);
        ASSERT_EQ(frames(c, 3).size(), 3u);
        const auto conflated_before = server_->stats().frames_conflated;
        const std::uint64_t published_at_pause = published_;
        std::this_thread::sleep_for(200ms * kSlowdown);
        // Read until a frame is fresh; the stale ones before it are what waited in the kernel.
        const bool tcp = endpoint.starts_with("tcp");
        std::vector<v1::Frame> stale;
        std::optional<v1::Frame> fresh;
        std::uint64_t published_before_fresh = 0;
        for (int reads = 0; reads < 4 && !fresh; ++reads) {
            published_before_fresh = published_;
            auto f = frames(c, 1);
            ASSERT_EQ(f.size(), 1u);
            const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
            if (now - f[0].tick_monotonic_ns() < 100'000'000LL * kSlowdown)
                fresh = f[0];
            else
                stale.push_back(f[0]);
        }
        ASSERT_TRUE(fresh.has_value()) << "4 frames read, all older than 100 ms";
        // Unix: the one frame written after the last read. TCP: the newest of what its
        // receive buffer got, then the rest of the one the server's kernel held. With frames
        // queued in the kernel there would be dozens, each the next seq.
        EXPECT_LE(stale.size(), tcp ? 2u : 1u);
        if (!tcp) {
            // The frame written after the last read waited, and only it.
            ASSERT_EQ(stale.size(), 1u);
            EXPECT_LE(stale.front().seq(), published_at_pause + 20);
        }
        EXPECT_GE(fresh->seq() + 5, published_before_fresh);
        if (!stale.empty()) {
            EXPECT_GT(fresh->seq(), stale.back().seq() + 50);
        }
        EXPECT_GT(server_->stats().frames_conflated, conflated_before + 50);
    }
    logging = false;
    logger_thread.join();
    EXPECT_EQ(logger_gaps, 0u);
    EXPECT_GT(logger_frames, 100u);
    EXPECT_EQ(server_->stats().frames_dropped, 0u);
}

// Paced LATEST (minor 4): after a frame is written, nothing more is until the client says
// FrameRead for it, over TCP as over the Unix socket; then the newest frame goes with the next
// tick, not the one after the last read. An older seq frees nothing. Unpaced over TCP, by contrast,
// the frames of a pause sit in the client's receive buffer.
TEST_P(ServerTest, PacedLatestWritesAFrameOnlyOnceTheLastOneWasRead) {
    for (const std::string& endpoint : {tcp_, "unix:" + sock_}) {
        SCOPED_TRACE(endpoint);
        RawLatest c(endpoint, true);
        ASSERT_TRUE(c.connected());
        EXPECT_TRUE(c.welcome.subscription().paced());
        const auto first = c.frame(2000ms * kSlowdown);
        ASSERT_TRUE(first.has_value());
        const auto conflated_before = server_->stats().frames_conflated;
        EXPECT_TRUE(c.framesWithin(200ms * kSlowdown).empty())
            << "frames written before the first was read";
        const std::uint64_t published_at_read = published_;
        c.frameRead(first->seq());
        const auto second = c.frame(2000ms * kSlowdown);
        ASSERT_TRUE(second.has_value()) << "no frame after FrameRead";
        // The publisher went on meanwhile (fewer ticks than its 1 kHz on a loaded host: 91 in
        // the wait once, with CTest at two tests per core), and what follows the read is the
        // newest frame, not the one after the first.
        ASSERT_GT(published_at_read, first->seq() + 20) << "the publisher stood still";
        EXPECT_GE(second->seq() + 5, published_at_read) << "not the newest when read";
        EXPECT_GT(second->seq(), first->seq() + 10);
        c.frameRead(first->seq()); // older than the frame written: still awaited
        EXPECT_TRUE(c.framesWithin(100ms * kSlowdown).empty());
        // Said for each: a stream, one frame at a time, in order.
        std::uint64_t last = second->seq();
        for (int i = 0; i < 20; ++i) {
            c.frameRead(last);
            const auto f = c.frame(2000ms * kSlowdown);
            ASSERT_TRUE(f.has_value()) << "stream stopped after " << i << " frames";
            EXPECT_GT(f->seq(), last);
            last = f->seq();
        }
        EXPECT_GT(server_->stats().frames_conflated, conflated_before + 10);
    }
    RawLatest unpaced(tcp_, false);
    ASSERT_TRUE(unpaced.connected());
    EXPECT_FALSE(unpaced.welcome.subscription().paced());
    ASSERT_TRUE(unpaced.frame(2000ms * kSlowdown).has_value());
    EXPECT_GE(unpaced.framesWithin(200ms * kSlowdown).size(), 2u);
}

// max_rate_hz: at most one frame per interval (7/8 of one, on the tick grid), each the newest
// when due; EVERY_FRAME ignores it.
TEST_P(ServerTest, MaxRateDecimatesLatestByTime) {
    client::Client c;
    client::Options o;
    o.max_rate_hz = 50;
    c.connect(tcp_, o);
    EXPECT_DOUBLE_EQ(c.welcome().subscription().max_rate_hz(), 50.0);
    auto f = frames(c, 12);
    ASSERT_EQ(f.size(), 12u);
    for (std::size_t i = 1; i < f.size(); ++i) {
        // 20 ms interval: 17.5 ms at least by the frames' own times, where every tick's frame
        // would be 1 ms apart. (Not by seqs: a publisher starved on a loaded host, under a
        // sanitizer, may publish a single frame in 20 ms, seen once in a full ASan run.)
        EXPECT_GE(f[i].tick_monotonic_ns() - f[i - 1].tick_monotonic_ns(), 17'500'000LL) << i;
        EXPECT_GT(f[i].seq(), f[i - 1].seq()) << i;
    }
    // The newest when due: the frame read is no older than the interval plus slack.
    const auto read_at = std::chrono::steady_clock::now().time_since_epoch().count();
    auto last = frames(c, 1);
    ASSERT_EQ(last.size(), 1u);
    EXPECT_LT(std::chrono::steady_clock::now().time_since_epoch().count() -
                  last[0].tick_monotonic_ns(),
              100'000'000LL * kSlowdown);
    EXPECT_GT(last[0].tick_monotonic_ns(), read_at - 100'000'000LL * kSlowdown);

    client::Client logger;
    auto e = everyFrame();
    e.subscription.set_max_rate_hz(50);
    logger.connect(tcp_, e);
    EXPECT_EQ(logger.welcome().subscription().max_rate_hz(), 0.0);
    auto lf = frames(logger, 20);
    ASSERT_EQ(lf.size(), 20u);
    for (std::size_t i = 1; i < lf.size(); ++i)
        ASSERT_EQ(lf[i].seq(), lf[i - 1].seq() + 1);
}

// The client library's defaults: a LATEST subscription goes out at 60 Hz unless it says
// otherwise; EVERY_FRAME and no_frames ones are sent as they are.
TEST(ClientOptions, LatestDefaultsToTheDisplayRate) {
    client::Options o;
    EXPECT_DOUBLE_EQ(client::helloSubscription(o).max_rate_hz(), client::kDefaultMaxRateHz);
    o.subscription.set_max_rate_hz(90);
    EXPECT_DOUBLE_EQ(client::helloSubscription(o).max_rate_hz(), 90.0);
    o.subscription.set_max_rate_hz(0);
    o.max_rate_hz = 0;
    EXPECT_EQ(client::helloSubscription(o).max_rate_hz(), 0.0);
    o.max_rate_hz = 75;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    EXPECT_EQ(client::helloSubscription(o).max_rate_hz(), 0.0);
    o.subscription.set_delivery(v1::DELIVERY_LATEST);
    o.subscription.set_no_frames(true);
    EXPECT_EQ(client::helloSubscription(o).max_rate_hz(), 0.0);
}

// Paced LATEST by default (pace_latest); the library then says FrameRead for each frame it
// returns, so a client reading with next() alone gets a stream, and an unpaced one too.
TEST_P(ServerTest, TheLibraryPacesLatestByDefaultAndKeepsTheStreamGoing) {
    client::Options o;
    EXPECT_TRUE(client::helloSubscription(o).paced()) << "paced unless told otherwise";
    o.pace_latest = false;
    EXPECT_FALSE(client::helloSubscription(o).paced());
    o.pace_latest = true;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    EXPECT_FALSE(client::helloSubscription(o).paced());
    for (const bool paced : {true, false}) {
        SCOPED_TRACE(paced ? "paced" : "unpaced");
        client::Client c;
        client::Options latest;
        latest.max_rate_hz = 0;
        latest.pace_latest = paced;
        c.connect(tcp_, latest);
        EXPECT_EQ(c.welcome().subscription().paced(), paced);
        const auto f = frames(c, 100);
        ASSERT_EQ(f.size(), 100u);
        for (std::size_t i = 1; i < f.size(); ++i)
            ASSERT_GT(f[i].seq(), f[i - 1].seq());
    }
}

INSTANTIATE_TEST_SUITE_P(Shards, ServerTest, HANDD_SHARDS, paramName);
