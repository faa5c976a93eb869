// Who handd-web lets in at accept: TLS handshakes in progress apart from the viewers' slots,
// each with its bound, and each peer's share of both, so that one peer cannot starve another.
// links: handd_web_core
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clients/web/core/admission.hpp"

namespace handd::web {
namespace {

using Refusal = Admission::Refusal;

AdmissionLimits limits(std::size_t connections, std::size_t handshakes, std::size_t per_peer,
                       std::size_t handshakes_per_peer) {
    AdmissionLimits l;
    l.connections = connections;
    l.handshakes = handshakes;
    l.per_peer = per_peer;
    l.handshakes_per_peer = handshakes_per_peer;
    return l;
}

// The auditor's flood: one peer opens far more handshakes than it may; another peer still
// gets in, and the viewers' slots hold none of the flood's.
TEST(Admission, OnePeersHandshakesLeaveOthersTheirShare) {
    Admission a(limits(100, 50, 20, 8));
    std::vector<Admission::Ticket> flood(300);
    int refused_peer = 0, refused_handshakes = 0;
    for (auto& t : flood) {
        const Refusal r = a.admit("loopback uid 65534", true, t);
        refused_peer += r == Refusal::kPeer;
        refused_handshakes += r == Refusal::kPeerHandshakes;
    }
    EXPECT_EQ(a.peerHandshakes("loopback uid 65534"), 8u);
    EXPECT_EQ(refused_handshakes, 292);
    EXPECT_EQ(refused_peer, 0);
    EXPECT_EQ(a.connections(), 0u); // handshakes hold no viewer's slot
    Admission::Ticket viewer;
    ASSERT_EQ(a.admit("loopback uid 0", true, viewer), Refusal::kNone);
    EXPECT_TRUE(viewer.handshakeDone());
    EXPECT_FALSE(viewer.inHandshake());
    EXPECT_EQ(a.connections(), 1u);
    EXPECT_EQ(a.handshakes(), 8u);
}

// Past the handshake a peer still holds at most per_peer connections, handshakes included.
TEST(Admission, APeersConnectionsAreBoundedWithItsHandshakes) {
    Admission a(limits(100, 50, 4, 2));
    std::vector<Admission::Ticket> t(6);
    for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(a.admit("10.0.0.1", true, t[i]), Refusal::kNone);
        ASSERT_TRUE(t[i].handshakeDone());
    }
    ASSERT_EQ(a.admit("10.0.0.1", true, t[3]), Refusal::kNone);
    EXPECT_EQ(a.admit("10.0.0.1", true, t[4]), Refusal::kPeer);
    EXPECT_FALSE(t[4].valid());
    EXPECT_EQ(a.admit("10.0.0.1", false, t[4]), Refusal::kPeer);
    EXPECT_EQ(a.admit("10.0.0.2", false, t[5]), Refusal::kNone);
    EXPECT_EQ(a.peerConnections("10.0.0.1"), 4u);
    t[0] = Admission::Ticket(); // one closed: room again
    EXPECT_EQ(a.admit("10.0.0.1", true, t[0]), Refusal::kNone);
}

TEST(Admission, TheGatewayWideBoundsHold) {
    Admission a(limits(2, 3, 100, 100));
    std::vector<Admission::Ticket> t(8);
    for (int i = 0; i < 3; ++i)
        ASSERT_EQ(a.admit("p" + std::to_string(i), true, t[i]), Refusal::kNone);
    EXPECT_EQ(a.roomFor(true), Refusal::kHandshakes);
    EXPECT_EQ(a.admit("p9", true, t[3]), Refusal::kHandshakes);
    EXPECT_TRUE(t[0].handshakeDone());
    EXPECT_TRUE(t[1].handshakeDone());
    // The slots are full: a third handshake's end finds none, and it stays a handshake.
    EXPECT_FALSE(t[2].handshakeDone());
    EXPECT_TRUE(t[2].inHandshake());
    EXPECT_EQ(a.admit("p9", false, t[4]), Refusal::kConnections);
    EXPECT_EQ(a.connections(), 2u);
    EXPECT_EQ(a.handshakes(), 1u);
}

// A ticket moved (an HTTP connection become a WebSocket) counts once; every ticket gone, the
// peer table is empty.
TEST(Admission, ATicketCountsOnceAndGoesWithItsConnection) {
    Admission a(limits(10, 10, 10, 10));
    {
        Admission::Ticket http;
        ASSERT_EQ(a.admit("peer", true, http), Refusal::kNone);
        ASSERT_TRUE(http.handshakeDone());
        Admission::Ticket ws(std::move(http));
        EXPECT_FALSE(http.valid());
        EXPECT_EQ(a.peerConnections("peer"), 1u);
        Admission::Ticket other;
        ASSERT_EQ(a.admit("peer", false, other), Refusal::kNone);
        other = std::move(ws);
        EXPECT_EQ(a.peerConnections("peer"), 1u);
        EXPECT_EQ(a.connections(), 1u);
    }
    EXPECT_EQ(a.connections(), 0u);
    EXPECT_EQ(a.handshakes(), 0u);
    EXPECT_EQ(a.peers(), 0u);
}

} // namespace
} // namespace handd::web
