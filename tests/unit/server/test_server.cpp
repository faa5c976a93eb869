// Server over real loopback sockets, against fake daemon hooks and a publisher thread: the
// handshake, contents, every-frame delivery, bad peers, control, ping, a paused reader.
// links: handd_server handd_client handd_client_seam handd_wire
// shards: 2
#include "tests/client_seam/client_seam.hpp"
#include "tests/unit/server/server_fixture.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;

TEST_P(ServerTest, HandshakeGivesWelcomeWithSessionAndSubscription) {
    client::Client c;
    auto o = everyFrame();
    o.subscription.set_decimation(5);
    c.connect(tcp_, o);
    EXPECT_EQ(c.welcome().hand().sensors_size(), 15);
    EXPECT_GT(c.welcome().session_id(), 0u);
    EXPECT_EQ(c.welcome().subscription().decimation(), 5u);
    auto f = frames(c, 5);
    ASSERT_EQ(f.size(), 5u);
    for (size_t i = 0; i < f.size(); ++i) {
        EXPECT_EQ(f[i].seq() % 5, 0u);
        if (i > 0) {
            EXPECT_EQ(f[i].seq(), f[i - 1].seq() + 5);
        }
    }
}

TEST_P(ServerTest, ContentsFilterStripsUnaskedParts) {
    client::Client c;
    client::Options o;
    o.subscription.add_contents(v1::CONTENT_OBJECTS);
    c.connect("unix:" + sock_, o);
    auto f = frames(c, 3);
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(f[0].objects_size(), 1);
    EXPECT_EQ(f[0].sensors_size(), 0);
    EXPECT_EQ(f[0].openxr_joints_size(), 0);
    EXPECT_GT(f[0].seq(), 0u);
}

TEST_P(ServerTest, EveryFrameHasNoGapsAndTwoClientsAgree) {
    client::Client a, b;
    a.connect(tcp_, everyFrame());
    b.connect("unix:" + sock_, everyFrame());
    // Both are read in turn: a client left unread would rightly be dropped as too slow.
    std::vector<v1::Frame> fa, fb;
    for (int i = 0; i < 200; ++i) {
        for (auto [c, out] : {std::pair{&a, &fa}, std::pair{&b, &fb}}) {
            auto f = frames(*c, 1);
            ASSERT_EQ(f.size(), 1u);
            out->push_back(f[0]);
        }
    }
    for (size_t i = 1; i < fa.size(); ++i) {
        ASSERT_EQ(fa[i].seq(), fa[i - 1].seq() + 1);
        ASSERT_EQ(fb[i].seq(), fb[i - 1].seq() + 1);
    }
    // The same numbering: where the streams overlap, one sequence number is one frame.
    const std::uint64_t first = std::max(fa.front().seq(), fb.front().seq());
    const std::uint64_t last = std::min(fa.back().seq(), fb.back().seq());
    ASSERT_LT(first, last);
    for (std::uint64_t seq = first; seq <= last; ++seq) {
        ASSERT_EQ(fa[seq - fa.front().seq()].tick_monotonic_ns(),
                  fb[seq - fb.front().seq()].tick_monotonic_ns());
    }
}

TEST_P(ServerTest, NonReaderIsDroppedWhileReaderKeepsEveryFrame) {
    client::Client reader, stalled;
    reader.connect(tcp_, everyFrame());
    stalled.connect(tcp_, everyFrame());
    // The stalled client never reads; shrink nothing, the timeout does the work.
    auto first = frames(reader, 1);
    ASSERT_EQ(first.size(), 1u);
    std::uint64_t last = first[0].seq();
    const auto until = std::chrono::steady_clock::now() + 6s;
    v1::ServerMessage m;
    std::uint64_t got = 0;
    while (std::chrono::steady_clock::now() < until &&
           server_->stats().disconnects["write_timeout"] == 0) {
        ASSERT_TRUE(reader.next(m, 2000ms));
        if (m.has_frame()) {
            ASSERT_EQ(m.frame().seq(), last + 1);
            last = m.frame().seq();
            ++got;
        }
        ASSERT_FALSE(m.has_event() && m.event().has_frames_dropped());
    }
    EXPECT_EQ(server_->stats().disconnects["write_timeout"], 1u);
    EXPECT_GT(got, 0u);
}

TEST_P(ServerTest, OversizedLengthGetsGoodbyeOthersUnaffected) {
    client::Client bad, good;
    bad.connect(tcp_);
    good.connect(tcp_);
    std::string prefix;
    wire::appendVarint(1 << 20, prefix);
    handd::testing::sendRaw(bad, prefix);
    v1::ServerMessage m;
    bool bye = false;
    while (!bye && bad.next(m, 2000ms))
        bye = m.has_goodbye();
    ASSERT_TRUE(bye);
    EXPECT_EQ(m.goodbye().reason(), v1::GOODBYE_REASON_MESSAGE_TOO_LARGE);
    EXPECT_EQ(frames(good, 3).size(), 3u);
}

TEST_P(ServerTest, MalformedMessageGetsGoodbye) {
    client::Client bad;
    bad.connect(tcp_);
    std::string msg;
    wire::appendVarint(3, msg);
    msg += "\xff\xff\xff";
    handd::testing::sendRaw(bad, msg);
    v1::ServerMessage m;
    bool bye = false;
    while (!bye && bad.next(m, 2000ms))
        bye = m.has_goodbye();
    ASSERT_TRUE(bye);
    EXPECT_EQ(m.goodbye().reason(), v1::GOODBYE_REASON_MALFORMED);
}

TEST_P(ServerTest, WrongMajorVersionGetsGoodbye) {
    client::Client c;
    EXPECT_THROW(handd::testing::connectAsMajor(c, tcp_, 2), std::runtime_error);
    ASSERT_TRUE(c.goodbye().has_value());
    EXPECT_EQ(c.goodbye()->reason(), v1::GOODBYE_REASON_VERSION_MISMATCH);
    EXPECT_NE(c.goodbye()->message().find("major"), std::string::npos);
}

TEST_P(ServerTest, ControlAuthorisation) {
    client::Client tcp, local;
    client::Options o;
    o.subscription.set_no_frames(true);
    tcp.connect(tcp_, o);
    v1::Control c;
    c.mutable_reset_contacts();
    auto refused = tcp.control(c);
    EXPECT_FALSE(refused.ok());
    EXPECT_NE(refused.message().find("not authorised"), std::string::npos);
    EXPECT_EQ(hooks_.controls.load(), 0);
    EXPECT_EQ(server_->stats().control_refused, 1u);

    c.set_auth_token("sesame");
    auto ok = tcp.control(c);
    EXPECT_TRUE(ok.ok());
    EXPECT_EQ(ok.message(), "reset");

    // Same uid on the Unix socket: no token needed.
    local.connect("unix:" + sock_, o);
    v1::Control status;
    status.mutable_status();
    auto s = local.control(status);
    EXPECT_TRUE(s.ok());
    EXPECT_GE(s.status().server().clients(), 2u);
    EXPECT_EQ(s.status().server().write_path(), GetParam().io_uring ? "io_uring" : "sendmsg");
    EXPECT_EQ(hooks_.controls.load(), 2);
}

TEST_P(ServerTest, PingEchoesClientTime) {
    client::Client c;
    c.connect(tcp_);
    auto pong = c.ping();
    EXPECT_GT(pong.server().monotonic_ns(), 0);
    EXPECT_GT(pong.server().wall_ns(), 1'600'000'000'000'000'000LL);
}

// A reader that pauses until its socket is full (32 KB frames at 1 kHz), then resumes well
// within the write timeout: the write that went out in part is finished by Asio, so the
// stream it reads afterwards is intact: every seq either arrives, in order, or is counted
// in a FramesDropped event.
TEST_P(ServerTest, PausedReaderResumesOnAnIntactStream) {
    client::Client c;
    c.connect(tcp_, everyFrame());
    auto first = frames(c, 1);
    ASSERT_EQ(first.size(), 1u);
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    while (server_->stats().writes_deferred == 0 && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(2ms);
    ASSERT_GT(server_->stats().writes_deferred, 0u) << "the socket never filled";
    std::this_thread::sleep_for(50ms); // the deferred write waits, far under the 300 ms timeout
    std::uint64_t expected = first[0].seq() + 1, received = 0, dropped = 0;
    v1::ServerMessage m;
    while (received < 400) {
        ASSERT_TRUE(c.next(m, 2000ms)) << "stream broke after " << received << " frames";
        if (m.has_event() && m.event().has_frames_dropped()) {
            const auto& d = m.event().frames_dropped();
            ASSERT_EQ(d.first_seq(), expected);
            ASSERT_EQ(d.last_seq() - d.first_seq() + 1, d.count());
            expected = d.last_seq() + 1;
            dropped += d.count();
        } else if (m.has_frame()) {
            ASSERT_EQ(m.frame().seq(), expected);
            ++expected;
            ++received;
        }
    }
    EXPECT_EQ(server_->stats().frames_dropped, dropped);
    v1::Control status;
    status.mutable_status();
    client::Client local;
    local.connect("unix:" + sock_);
    EXPECT_GT(local.control(status).status().server().writes_deferred(), 0u);
    EXPECT_EQ(server_->stats().disconnects["write_timeout"], 0u);
}

// A reader slower than the stream that keeps reading: each write it has pending takes far
// longer than the write timeout to drain (a batch of 32 KB frames through a 4 KiB receive
// buffer read 4 KiB every 2 ms), yet the socket takes bytes all along, so the session stays;
// its losses are told, which is the slow-consumer policy's business, not the write timeout's.
TEST_P(ServerTest, ASlowReaderThatKeepsReadingIsNotDroppedByTheWriteTimeout) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    const int small = 4096;
    ASSERT_EQ(::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof(small)), 0);
    const auto ep = wire::Endpoint::parse(tcp_);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(ep.port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)), 0);
    v1::ClientMessage hello;
    hello.mutable_hello()->set_protocol_major(1);
    hello.mutable_hello()->set_protocol_minor(wire::kProtocolMinor);
    hello.mutable_hello()->mutable_subscription()->set_delivery(v1::DELIVERY_EVERY_FRAME);
    const auto bytes = wire::encodeDelimited(hello);
    ASSERT_EQ(::send(fd, bytes->data(), bytes->size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes->size()));
    const auto deferred_before = server_->stats().writes_deferred;
    std::size_t read = 0;
    char buffer[4096];
    const auto until = std::chrono::steady_clock::now() + 1500ms * kSlowdown;
    while (std::chrono::steady_clock::now() < until) {
        pollfd p{fd, POLLIN, 0};
        ASSERT_EQ(::poll(&p, 1, 2000), 1) << "the stream stopped after " << read << " bytes";
        const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
        ASSERT_GT(n, 0) << "closed after " << read
                        << " bytes: " << server_->stats().disconnects["write_timeout"]
                        << " write timeouts";
        read += static_cast<std::size_t>(n);
        std::this_thread::sleep_for(2ms);
    }
    const auto timeouts = server_->stats().disconnects["write_timeout"];
    ::close(fd);
    EXPECT_EQ(timeouts, 0u) << "before the close";
    EXPECT_GT(server_->stats().writes_deferred, deferred_before) << "no write was ever pending";
    EXPECT_GT(read, 200'000u); // some 2 MB/s at most, far under the stream's 32 MB/s
    EXPECT_EQ(server_->stats().disconnects["write_timeout"], 0u);
}

INSTANTIATE_TEST_SUITE_P(Shards, ServerTest, HANDD_SHARDS, paramName);
