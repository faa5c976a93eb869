// Hostile WebSocket input and idle crowds leave a healthy viewer its frames.
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

// A raw socket upgraded to foxglove.websocket.v1 (the 101 response read, nothing else).
int rawWebSocket(int port, int receive_buffer = 0) {
    const int fd = rawConnect(port, receive_buffer);
    sendAll(fd, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
    std::string got;
    while (got.find("\r\n\r\n") == std::string::npos) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 5000) <= 0)
            break;
        char c;
        if (::recv(fd, &c, 1, 0) != 1)
            break;
        got.push_back(c);
    }
    EXPECT_NE(got.find(" 101 "), std::string::npos) << got;
    return fd;
}

// A masked client frame: `first` is FIN|opcode, the 64-bit length as given (it may lie).
std::string clientFrame(unsigned char first, const std::string& payload, std::uint64_t length) {
    std::string f(1, static_cast<char>(first));
    if (length < 126) {
        f.push_back(static_cast<char>(0x80 | length));
    } else {
        f.push_back(static_cast<char>(0x80 | 127));
        for (int i = 7; i >= 0; --i)
            f.push_back(static_cast<char>((length >> (8 * i)) & 0xff));
    }
    f += std::string("\x01\x02\x03\x04", 4);
    for (std::size_t i = 0; i < payload.size(); ++i)
        f.push_back(static_cast<char>(payload[i] ^ "\x01\x02\x03\x04"[i % 4]));
    return f;
}

// The healthy viewer: subscribed to frames, it gets `count` new ones.
void expectFrames(WsClient& viewer, int count, const GatewayProcess& gateway) {
    for (int i = 0; i < count; ++i) {
        MessageData d;
        ASSERT_TRUE(nextData(viewer, 1, d)) << "frame " << i << ": " << gateway.log();
    }
}

TEST_F(WebStream, HostileFramesAreDroppedAndTheViewerKeepsItsFrames) {
    WsClient viewer(gateway_->port());
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectFrames(viewer, 5, *gateway_);

    // A length beyond the message cap (64 KiB), announced and never sent.
    const int big = rawWebSocket(gateway_->port());
    sendAll(big, clientFrame(0x82, "", 1ull << 40));
    // A reserved opcode.
    const int opcode = rawWebSocket(gateway_->port());
    sendAll(opcode, clientFrame(0x83, "x", 1));
    // An unmasked client frame.
    const int unmasked = rawWebSocket(gateway_->port());
    sendAll(unmasked, std::string("\x81\x02hi", 4));
    // Text that is not UTF-8.
    const int utf8 = rawWebSocket(gateway_->port());
    sendAll(utf8, clientFrame(0x81, "\xff\xfe", 2));
    for (const int fd : {big, opcode, unmasked, utf8}) {
        EXPECT_TRUE(closedByServer(fd, 5000));
        ::close(fd);
    }
    // Valid frames with bad content: answered with an error status, the connection kept.
    WsClient confused(gateway_->port());
    for (const char* text : {"not json", "[]", R"({"op":"subscribe"})",
                             R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                             R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})",
                             R"({"op":"setParameters","parameters":[]})"})
        confused.sendText(text);
    confused.sendBinary(std::string("\x01\x00\x00\x00\x00", 5));
    int errors = 0;
    WsClient::Message m;
    while (errors < 7 && confused.read(m, std::chrono::seconds(5)))
        if (m.text && m.data.find("\"op\":\"status\"") != std::string::npos &&
            m.data.find("\"level\":2") != std::string::npos)
            ++errors;
    EXPECT_EQ(errors, 7);
    EXPECT_FALSE(confused.closed());
    expectFrames(viewer, 20, *gateway_);
    EXPECT_NE(gateway_->log().find("WebSocket message too large"), std::string::npos)
        << gateway_->log();
}

TEST_F(WebStream, AViewerThatStopsReadingIsDroppedAfterTheStallTimeout) {
    WsClient viewer(gateway_->port());
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    // A small receive buffer it never reads: the gateway's send queue to it cannot drain.
    const int silent = rawWebSocket(gateway_->port(), 4096);
    const std::string sub = subscribeJson({{1, kFrameChannel, 0}});
    sendAll(silent, clientFrame(0x81, sub, sub.size()));
    // The gateway's --stall-timeout is 5 s here; the viewer meanwhile gets its frames.
    expectFrames(viewer, 30, *gateway_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    // The viewer keeps reading meanwhile (one that did not would be dropped as well).
    MessageData d;
    while (gateway_->log().find("WebSocket dropped: stalled") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
        ASSERT_TRUE(nextData(viewer, 1, d)) << gateway_->log();
    EXPECT_NE(gateway_->log().find("WebSocket dropped: stalled"), std::string::npos)
        << gateway_->log();
    EXPECT_TRUE(closedByServer(silent, 5000));
    ::close(silent);
    expectFrames(viewer, 10, *gateway_);
}

// One peer's idle sockets within its budget (--max-connections-per-peer, 64) leave its viewer
// its frames; the thousand past it are closed at accept, not held (another peer's flood:
// WebTls.AnotherUsersFloodOfSilentHandshakesLocksNoViewerOut).
TEST_F(WebStream, AThousandIdleSocketsLeaveAViewerItsFrames) {
    rlimit limit{};
    getrlimit(RLIMIT_NOFILE, &limit);
    if (limit.rlim_cur < 2200 && limit.rlim_max >= 2200) {
        limit.rlim_cur = 2200;
        setrlimit(RLIMIT_NOFILE, &limit);
    }
    std::vector<int> idle;
    // 50 that never send a request, 10 upgraded that never subscribe nor read.
    for (int i = 0; i < 50; ++i)
        idle.push_back(rawConnect(gateway_->port()));
    for (int i = 0; i < 10; ++i)
        idle.push_back(rawWebSocket(gateway_->port()));
    for (const int fd : idle)
        ASSERT_GE(fd, 0);
    // The viewer after them (one that does not read while they open would be dropped).
    WsClient viewer(gateway_->port());
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectFrames(viewer, 50, *gateway_);
    // A thousand more from this peer: past its 64, closed at once.
    std::vector<int> more;
    for (int i = 0; i < 1000; ++i)
        more.push_back(rawConnect(gateway_->port()));
    EXPECT_TRUE(closedByServer(more.back(), 2000));
    for (const int fd : more)
        ::close(fd);
    EXPECT_NE(gateway_->log().find("too many connections from one peer"), std::string::npos)
        << gateway_->log();
    expectFrames(viewer, 10, *gateway_);
    for (const int fd : idle)
        ::close(fd);
    // A new page load still works.
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/")), 200);
    expectFrames(viewer, 10, *gateway_);
}

// A client's text never reaches the log as it is: an op named with the viewer token (a
// viewer who pasted it into the wrong field) is refused, and the log gives its length alone;
// a Foxglove op the gateway does not take is still named.
TEST(WebLog, AnUnknownOpsNameIsNotLogged) {
    constexpr const char* kToken = "viewer-token-0123456789abcdef0123456789abcdef";
    char tmpl[] = "/tmp/handd-web-log-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string file = std::string(tmpl) + "/viewer.token";
    std::ofstream(file) << kToken << "\n";
    ::chmod(file.c_str(), 0600); // handd-web refuses a token file others may read
    DaemonProcess daemon;
    {
        // Loopback needs no token here: the viewer comes in without signing in.
        GatewayProcess gateway(daemon.unix(), {"--viewer-token-file", file});
        WsClient c(gateway.port());
        c.sendText(std::string(R"({"op":")") + kToken + R"("})");
        c.sendText(R"({"op":"getParameters","parameterNames":[]})");
        int refused = 0;
        WsClient::Message m;
        while (refused < 2 && c.read(m, std::chrono::seconds(5)))
            if (m.text && m.data.find("\"level\":2") != std::string::npos)
                ++refused;
        EXPECT_EQ(refused, 2);
        for (int i = 0; i < 100 && gateway.log().find("getParameters") == std::string::npos; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        const std::string log = gateway.log();
        EXPECT_EQ(log.find(kToken), std::string::npos) << log;
        EXPECT_EQ(log.find("viewer-token-"), std::string::npos) << log; // no part of it either
        EXPECT_NE(log.find("client message refused: an op unknown to foxglove.websocket.v1 "
                           "(its name 45 bytes, not shown)"),
                  std::string::npos)
            << log;
        EXPECT_NE(log.find("op \"getParameters\" is not supported"), std::string::npos) << log;
    }
    std::remove(file.c_str());
    ::rmdir(tmpl);
}

} // namespace
} // namespace handd::testing
