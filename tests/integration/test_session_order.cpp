// Sessions against the real daemon as careless or hostile peers hold them: a LATEST client that
// never reads is dropped after its grace and a paused one is kept; replies never precede the
// Welcome; a client that shuts its sending side still gets everything it asked for.
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/integration/raw_peer.hpp"
#include "wire/framing.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::string config(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

// Every message the server sends on `fd` until it closes, `deadline`, or `enough` says so;
// `closed` says whether it closed. `reader` holds what came of a message cut by the deadline:
// a stream read in several calls goes through one reader.
template <typename Enough>
std::vector<v1::ServerMessage> readUntil(int fd, wire::DelimitedReader& reader,
                                         Clock::time_point deadline, bool& closed, Enough enough) {
    std::vector<v1::ServerMessage> out;
    closed = false;
    char buf[65536];
    while (Clock::now() < deadline) {
        pollfd p{fd, POLLIN, 0};
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (poll(&p, 1, static_cast<int>(std::max<long>(1, left.count()))) <= 0)
            continue;
        const ssize_t n = recv(fd, buf, sizeof(buf), 0);
        if (n <= 0) {
            closed = true;
            break;
        }
        reader.append(buf, static_cast<std::size_t>(n));
        std::string_view msg;
        while (reader.next(msg) == wire::ReadStatus::Message) {
            v1::ServerMessage m;
            m.ParseFromArray(msg.data(), static_cast<int>(msg.size()));
            out.push_back(std::move(m));
        }
        if (enough(out))
            break;
    }
    return out;
}

std::vector<v1::ServerMessage> readAll(int fd, wire::DelimitedReader& reader,
                                       Clock::time_point deadline, bool& closed) {
    return readUntil(fd, reader, deadline, closed, [](const auto&) { return false; });
}

std::vector<v1::ServerMessage> readAll(int fd, Clock::time_point deadline, bool& closed) {
    wire::DelimitedReader reader(16 << 20);
    return readAll(fd, reader, deadline, closed);
}

std::string latestHello(const std::string& name) {
    v1::ClientMessage m;
    m.mutable_hello()->set_protocol_major(1);
    m.mutable_hello()->set_protocol_minor(5);
    m.mutable_hello()->set_client_name(name);
    m.mutable_hello()->mutable_subscription()->set_delivery(v1::DELIVERY_LATEST);
    return delimited(m);
}

std::string control(std::uint64_t id, const std::string& token = "") {
    v1::ClientMessage m;
    m.mutable_control()->set_request_id(id);
    m.mutable_control()->set_auth_token(token);
    m.mutable_control()->mutable_status();
    return delimited(m);
}

std::string ping(std::int64_t t) {
    v1::ClientMessage m;
    m.mutable_ping()->set_client_time_ns(t);
    return delimited(m);
}

int smallReceiveBuffer(int port) {
    const int fd = connectTcp(port);
    const int bytes = 2048;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes));
    return fd;
}

} // namespace

// A renderer that never reads a byte (a 2 KiB receive buffer, as the review's 192 did) is
// dropped once it has read nothing for latest_unread_timeout_ms while frames were due; one
// that pauses for less than that and reads again is kept.
TEST(SessionOrder, ALatestClientThatReadsNothingIsDroppedAndAPausedOneKept) {
    DaemonProcess d({"--config", config("unread.toml", "[server]\nlatest_unread_timeout_ms = "
                                                       "1500\n")});
    const int silent = smallReceiveBuffer(d.port());
    ASSERT_TRUE(sendAll(silent, latestHello("silent")));
    const int paused = connectTcp(d.port());
    ASSERT_TRUE(sendAll(paused, latestHello("paused")));
    bool closed = false;
    wire::DelimitedReader paused_stream(16 << 20);
    auto got = readAll(paused, paused_stream, Clock::now() + 300ms, closed);
    ASSERT_FALSE(got.empty());
    std::this_thread::sleep_for(1000ms); // paused, within the grace
    got = readAll(paused, paused_stream, Clock::now() + 500ms, closed);
    EXPECT_FALSE(closed);
    std::this_thread::sleep_for(1000ms); // paused again: 3 s since start, 2 s since its last read
    std::this_thread::sleep_for(100ms);
    got = readAll(paused, paused_stream, Clock::now() + 1000ms, closed);
    EXPECT_FALSE(closed) << "a renderer paused within its grace was dropped";
    int frames = 0;
    for (const auto& m : got)
        frames += m.has_frame() ? 1 : 0;
    EXPECT_GT(frames, 5) << got.size() << " messages; the daemon's log:\n" << d.log();

    // The silent one: by now past its grace. What it was sent ends with the Goodbye when the
    // socket took it (its write may time out instead), then EOF.
    got = readAll(silent, Clock::now() + 5s, closed);
    EXPECT_TRUE(closed) << "a LATEST client that reads nothing is still held";
    ASSERT_FALSE(got.empty());
    EXPECT_TRUE(got.front().has_welcome());
    if (got.back().has_goodbye()) {
        EXPECT_EQ(got.back().goodbye().reason(), v1::GOODBYE_REASON_SLOW_CONSUMER);
        EXPECT_NE(got.back().goodbye().message().find("read nothing for 1500 ms"),
                  std::string::npos)
            << got.back().goodbye().message();
    }
    EXPECT_NE(d.log().find("disconnected: unread"), std::string::npos) << d.log();
    close(silent);
    close(paused);
}

// Hello and a Control in one write: the Welcome comes first, then the reply, every time (the
// refusal used to come first in 39 of 40 runs). Also for a Ping.
TEST(SessionOrder, RepliesNeverPrecedeTheWelcome) {
    // Refusals answered at once (no back-off), as the first ones from a peer are.
    DaemonProcess d({"--config", config("order.toml", "[server]\nauth_failures_free = 1000\n")});
    for (int run = 0; run < 40; ++run) {
        const int fd = connectTcp(d.port());
        ASSERT_TRUE(sendAll(fd, latestHello("eager") + control(9) + ping(77)));
        bool closed = false;
        wire::DelimitedReader reader(16 << 20);
        const auto got = readUntil(fd, reader, Clock::now() + 3s, closed, [](const auto& messages) {
            int answers = 0;
            for (const auto& m : messages)
                answers += m.has_control_reply() || m.has_pong() ? 1 : 0;
            return answers == 2;
        });
        ASSERT_FALSE(got.empty()) << run;
        EXPECT_TRUE(got.front().has_welcome())
            << "run " << run << ": first was " << got.front().msg_case();
        bool replied = false, ponged = false;
        for (const auto& m : got) {
            replied = replied || (m.has_control_reply() && m.control_reply().request_id() == 9 &&
                                  !m.control_reply().ok());
            ponged = ponged || (m.has_pong() && m.pong().client_time_ns() == 77);
        }
        EXPECT_TRUE(replied) << run;
        EXPECT_TRUE(ponged) << run;
        close(fd);
    }
}

// Hello, Controls and a Ping, then shutdown(SHUT_WR): the server answers all of it, then closes
// (the replies and even the Welcome were lost at random, more often over Unix).
TEST(SessionOrder, AHalfClosedClientGetsEveryReplyItAskedFor) {
    const std::string token_file = ::testing::TempDir() + "halfclose.token";
    { std::ofstream(token_file) << "0123456789abcdef0123456789abcdef\n"; }
    chmod(token_file.c_str(), 0600);
    DaemonProcess d({"--auth-token-file", token_file});
    for (int run = 0; run < 24; ++run) {
        const bool unix_peer = run % 2 == 1;
        const int fd = unix_peer ? connectUnix(d.socketPath()) : connectTcp(d.port());
        ASSERT_GE(fd, 0);
        const std::string token = unix_peer ? "" : "0123456789abcdef0123456789abcdef";
        v1::ClientMessage hello;
        hello.mutable_hello()->set_protocol_major(1);
        hello.mutable_hello()->set_protocol_minor(5);
        hello.mutable_hello()->mutable_subscription()->set_no_frames(true);
        ASSERT_TRUE(sendAll(fd, delimited(hello) + control(1, token) + control(2, token) +
                                    control(3, token) + ping(5)));
        shutdown(fd, SHUT_WR);
        bool closed = false;
        const auto got = readAll(fd, Clock::now() + 10s, closed);
        EXPECT_TRUE(closed) << run << ": the server never closed";
        ASSERT_FALSE(got.empty()) << run << (unix_peer ? " unix" : " tcp");
        EXPECT_TRUE(got.front().has_welcome()) << run;
        std::vector<std::uint64_t> replies;
        bool ponged = false;
        for (const auto& m : got) {
            if (m.has_control_reply()) {
                EXPECT_TRUE(m.control_reply().ok()) << m.control_reply().message();
                replies.push_back(m.control_reply().request_id());
            }
            ponged = ponged || m.has_pong();
        }
        EXPECT_EQ(replies, (std::vector<std::uint64_t>{1, 2, 3}))
            << "run " << run << (unix_peer ? " unix" : " tcp");
        EXPECT_TRUE(ponged) << run;
        close(fd);
    }
}

// A Ping before the Hello: its Pong follows the Welcome (docs/protocol.md: nothing but a
// Goodbye precedes the Welcome); it came first, over TCP and Unix alike.
TEST(SessionOrder, APongForAPingBeforeHelloFollowsTheWelcome) {
    DaemonProcess d;
    for (const bool unix_peer : {false, true}) {
        const int fd = unix_peer ? connectUnix(d.socketPath()) : connectTcp(d.port());
        ASSERT_GE(fd, 0);
        ASSERT_TRUE(sendAll(fd, ping(7) + ping(8)));
        std::this_thread::sleep_for(200ms); // the Pings read before the Hello comes
        v1::ClientMessage hello;
        hello.mutable_hello()->set_protocol_major(1);
        hello.mutable_hello()->set_protocol_minor(5);
        hello.mutable_hello()->mutable_subscription()->set_no_frames(true);
        ASSERT_TRUE(sendAll(fd, delimited(hello)));
        bool closed = false;
        wire::DelimitedReader reader(16 << 20);
        const auto got = readUntil(fd, reader, Clock::now() + 5s, closed, [](const auto& out) {
            int pongs = 0;
            for (const auto& m : out)
                pongs += m.has_pong() ? 1 : 0;
            return pongs == 2;
        });
        ASSERT_FALSE(got.empty()) << unix_peer;
        EXPECT_TRUE(got.front().has_welcome())
            << (unix_peer ? "unix" : "tcp") << ": first " << got.front().ShortDebugString();
        std::vector<std::int64_t> pongs;
        for (const auto& m : got)
            if (m.has_pong())
                pongs.push_back(m.pong().client_time_ns());
        EXPECT_EQ(pongs, (std::vector<std::int64_t>{7, 8}));
        close(fd);
    }
}

// A message cut short by a half-close can never complete: it is refused as malformed at once.
// It used to stretch the deadline to the 10 s of owed replies.
TEST(SessionOrder, AMessageTruncatedByAHalfCloseIsMalformed) {
    DaemonProcess d;
    for (const bool after_hello : {false, true}) {
        SCOPED_TRACE(after_hello ? "after its Hello" : "before its Hello");
        const int fd = connectTcp(d.port());
        ASSERT_GE(fd, 0);
        v1::ClientMessage hello;
        hello.mutable_hello()->set_protocol_major(1);
        hello.mutable_hello()->set_protocol_minor(5);
        hello.mutable_hello()->mutable_subscription()->set_no_frames(true);
        // A 100-byte message announced, one byte of it sent.
        ASSERT_TRUE(sendAll(fd, (after_hello ? delimited(hello) : std::string()) + "\x64\x08"));
        std::this_thread::sleep_for(100ms);
        shutdown(fd, SHUT_WR);
        bool closed = false;
        // Well short of the 10 s, past the 2 s handshake deadline's margin.
        const auto got = readAll(fd, Clock::now() + 6s, closed);
        EXPECT_TRUE(closed);
        ASSERT_FALSE(got.empty());
        ASSERT_TRUE(got.back().has_goodbye()) << got.back().ShortDebugString();
        EXPECT_EQ(got.back().goodbye().reason(), v1::GOODBYE_REASON_MALFORMED)
            << got.back().goodbye().message();
        EXPECT_NE(got.back().goodbye().message().find("input ended inside a message"),
                  std::string::npos);
        close(fd);
    }
}
