// The server's limits as units: admission budgets, the frame byte budget, the auth back-off,
// and the checks of client messages before a session acts on them.
// links: handd_server
#include <gtest/gtest.h>

#include "daemon/server/admission.hpp"
#include "daemon/server/auth_backoff.hpp"
#include "daemon/server/client_input.hpp"
#include "daemon/server/frame_budget.hpp"

using namespace handd;
using namespace handd::server;
using namespace std::chrono_literals;

namespace {

ServerConfig smallBudgets() {
    ServerConfig c;
    c.max_clients = 10;
    c.max_tcp_clients = 6;
    c.max_unix_clients = 5;
    c.own_uid_reserved = 2;
    c.max_clients_per_peer = 3;
    return c;
}

PeerKey tcp(const std::string& ip) {
    return PeerKey{false, ip, false};
}
PeerKey other(int uid) {
    return PeerKey{true, "uid " + std::to_string(uid), false};
}
PeerKey own() {
    return PeerKey{true, "uid 0", true};
}

std::string delimitedBody(const v1::ClientMessage& m) {
    return m.SerializeAsString();
}

} // namespace

TEST(Admission, PerPeerLimitCountsByAddress) {
    Admission a(smallBudgets());
    for (int i = 0; i < 3; ++i)
        EXPECT_FALSE(a.admit(tcp("127.0.0.1")));
    const auto refused = a.admit(tcp("127.0.0.1"));
    ASSERT_TRUE(refused);
    EXPECT_NE(refused->find("too many connections from 127.0.0.1"), std::string::npos);
    EXPECT_FALSE(a.admit(tcp("127.0.0.2"))); // another address has its own count
    a.release(tcp("127.0.0.1"));
    EXPECT_FALSE(a.admit(tcp("127.0.0.1"))); // a released slot is free again
    EXPECT_EQ(a.total(), 4u);
}

// Refusals being told (a Goodbye and its linger) are few, whatever the budgets; one ended
// makes room for the next.
TEST(Admission, OnlyKMaxRefusingRefusalsAreToldAtOnce) {
    Admission a(smallBudgets());
    for (std::size_t i = 0; i < kMaxRefusing; ++i)
        EXPECT_TRUE(a.startRefusal()) << i;
    EXPECT_FALSE(a.startRefusal());
    a.endRefusal();
    EXPECT_TRUE(a.startRefusal());
    EXPECT_FALSE(a.startRefusal());
    EXPECT_EQ(a.total(), 0u); // no client slot taken by any of them
}

TEST(Admission, TcpCannotTakeTheUnixBudgetNorTheReserve) {
    Admission a(smallBudgets());
    for (int i = 0; i < 6; ++i)
        EXPECT_FALSE(a.admit(tcp("10.0.0." + std::to_string(i))));
    const auto refused = a.admit(tcp("10.0.0.99"));
    ASSERT_TRUE(refused);
    EXPECT_NE(refused->find("TCP"), std::string::npos);
    // Unix peers of other users: up to the Unix budget less the reserve (and the overall one).
    EXPECT_FALSE(a.admit(other(1000)));
    EXPECT_FALSE(a.admit(other(1001)));
    EXPECT_TRUE(a.admit(other(1002))); // 8 of 10 taken: the last 2 are the reserve
    // The daemon's own uid still gets in, into the reserve.
    EXPECT_FALSE(a.admit(own()));
    EXPECT_FALSE(a.admit(own()));
    EXPECT_TRUE(a.admit(own())); // the overall budget is spent now
}

TEST(Admission, OwnUidIsExemptFromThePerPeerLimit) {
    Admission a(smallBudgets());
    for (int i = 0; i < 5; ++i)
        EXPECT_FALSE(a.admit(own())) << i;
    EXPECT_TRUE(a.admit(own())); // the Unix budget, reserve included
}

TEST(FrameBudget, NeverChargesPastItsLimit) {
    FrameBudget b(1000);
    EXPECT_TRUE(b.tryCharge(600));
    EXPECT_FALSE(b.tryCharge(401));
    EXPECT_TRUE(b.tryCharge(400));
    EXPECT_EQ(b.used(), 1000u);
    EXPECT_FALSE(b.tryCharge(1));
    b.release(600);
    EXPECT_TRUE(b.tryCharge(600));
    EXPECT_FALSE(b.tryCharge(SIZE_MAX)); // no overflow past the limit
}

TEST(AuthBackoff, FreeFailuresThenDoublingDelayAndOneLogPerWindow) {
    AuthBackoff backoff(3, 100ms);
    const auto t0 = AuthBackoff::Clock::now();
    int logged = 0;
    std::vector<std::chrono::milliseconds> delays;
    for (int i = 0; i < 2000; ++i) {
        const auto v = backoff.refused("127.0.0.1", t0 + std::chrono::microseconds(10 * i));
        logged += v.log ? 1 : 0;
        delays.push_back(v.delay);
    }
    EXPECT_EQ(logged, 1); // 2000 guesses in 20 ms: one line
    EXPECT_EQ(delays[0], 0ms);
    EXPECT_EQ(delays[2], 0ms);
    EXPECT_EQ(delays[3], 100ms);
    EXPECT_EQ(delays[4], 200ms);
    EXPECT_EQ(delays[1999], 1600ms); // capped at 16 times the base
    // A minute later the next refusal is logged with the count of those suppressed.
    const auto later = backoff.refused("127.0.0.1", t0 + 50s);
    EXPECT_TRUE(later.log);
    EXPECT_EQ(later.suppressed, 1999u);
    // Another peer has its own free failures.
    EXPECT_EQ(backoff.refused("127.0.0.2", t0).delay, 0ms);
}

TEST(AuthBackoff, AQuietWindowForgetsThePeer) {
    AuthBackoff backoff(1, 100ms);
    const auto t0 = AuthBackoff::Clock::now();
    backoff.refused("p", t0);
    EXPECT_EQ(backoff.refused("p", t0 + 1s).delay, 100ms);
    EXPECT_EQ(backoff.refused("p", t0 + 1s + AuthBackoff::kWindow + 1s).delay, 0ms);
}

TEST(ClientInput, HelloOnceOfMajorOneAndNameCut) {
    v1::ClientMessage m;
    m.mutable_hello()->set_protocol_major(1);
    m.mutable_hello()->set_client_name(std::string(500, 'n'));
    auto in = decodeClientMessage(delimitedBody(m), false);
    ASSERT_EQ(in.kind, ClientInput::Kind::Hello);
    EXPECT_EQ(in.message.hello().client_name().size(), kMaxClientName);
    in = decodeClientMessage(delimitedBody(m), true);
    EXPECT_EQ(in.kind, ClientInput::Kind::Refused);
    EXPECT_EQ(in.why, DisconnectReason::ProtocolViolation);
    m.mutable_hello()->set_protocol_major(2);
    in = decodeClientMessage(delimitedBody(m), false);
    EXPECT_EQ(in.reason, v1::GOODBYE_REASON_VERSION_MISMATCH);
}

TEST(ClientInput, ControlNeedsHelloACommandAndABoundedScene) {
    v1::ClientMessage m;
    m.mutable_control()->set_request_id(7);
    EXPECT_EQ(decodeClientMessage(delimitedBody(m), false).why,
              DisconnectReason::ProtocolViolation);
    auto in = decodeClientMessage(delimitedBody(m), true);
    ASSERT_EQ(in.kind, ClientInput::Kind::Control);
    EXPECT_EQ(in.reply_error, "control without a command");
    for (int i = 0; i <= kMaxSceneObjects; ++i)
        m.mutable_control()->mutable_load_scene()->add_objects()->set_id(i);
    in = decodeClientMessage(delimitedBody(m), true);
    EXPECT_EQ(in.reply_error, "scene has more than 16384 objects");
}

// FrameRead (minor 4) after Hello only; its seq, any value, goes to the session unchanged.
TEST(ClientInput, FrameReadNeedsHello) {
    v1::ClientMessage m;
    m.mutable_frame_read()->set_seq(UINT64_MAX);
    const auto early = decodeClientMessage(delimitedBody(m), false);
    EXPECT_EQ(early.kind, ClientInput::Kind::Refused);
    EXPECT_EQ(early.why, DisconnectReason::ProtocolViolation);
    EXPECT_NE(early.text.find("Hello before FrameRead"), std::string::npos);
    const auto in = decodeClientMessage(delimitedBody(m), true);
    ASSERT_EQ(in.kind, ClientInput::Kind::FrameRead);
    EXPECT_EQ(in.message.frame_read().seq(), UINT64_MAX);
}

TEST(ClientInput, GarbageAndFramingErrorsAreRefusedWithTheirReason) {
    const std::string garbage = "\xff\xff\xff\xff\x0f garbage";
    EXPECT_EQ(decodeClientMessage(garbage, true).reason, v1::GOODBYE_REASON_MALFORMED);
    const auto big = framingError(wire::ReadStatus::TooLarge, 1 << 20, 65536);
    EXPECT_EQ(big.reason, v1::GOODBYE_REASON_MESSAGE_TOO_LARGE);
    EXPECT_NE(big.text.find("1048576"), std::string::npos);
    EXPECT_EQ(framingError(wire::ReadStatus::BadLength, 0, 65536).why, DisconnectReason::Malformed);
}
