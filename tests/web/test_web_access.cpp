// The viewer token's sessions without a network: the form and cookie parsing, the bounded
// session table, the session lifetime, and the rate limits on wrong tokens, per address and
// from all. Two tests only:
// CTest starts the test binary for each, which costs more than these checks.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "clients/web/core/viewer_access.hpp"

namespace handd::web {
namespace {

using namespace std::chrono_literals;
constexpr const char* kToken = "a+b/c=d%e 0123456789abcdef";
// kToken as a form field: '+' is a space there, so the token's own '+' is escaped.
constexpr const char* kForm = "other=1&token=a%2Bb%2Fc%3Dd%25e+0123456789abcdef";
constexpr const char* kPeer = "192.0.2.7";

TEST(WebAccess, FormsAndCookiesAreParsedAndLoopbackIsFreeUnlessRequired) {
    EXPECT_EQ(ViewerAccess::formField(kForm, "token"), kToken);
    EXPECT_EQ(ViewerAccess::formField(kForm, "other"), "1");
    EXPECT_EQ(ViewerAccess::formField("token=%zz", "token"), "");
    EXPECT_EQ(ViewerAccess::formField("token=%4", "token"), "");
    EXPECT_EQ(ViewerAccess::formField("tokens=x", "token"), "");
    EXPECT_EQ(ViewerAccess::cookie("a=1; handd_session=ab12 ;b=2", "handd_session"), "ab12");
    EXPECT_EQ(ViewerAccess::cookie("xhandd_session=ab12", "handd_session"), "");
    // Who needs the token.
    EXPECT_FALSE(ViewerAccess("", false).needed(false));
    EXPECT_FALSE(ViewerAccess("t", false).needed(true));
    EXPECT_TRUE(ViewerAccess("t", false).needed(false));
    EXPECT_TRUE(ViewerAccess("t", true).needed(true));
}

TEST(WebAccess, SessionsOfTheRightTokenExpireAreBoundedAndWrongTokensLimited) {
    ViewerAccess access(kToken, true);
    const auto t0 = ViewerAccess::Clock::time_point{} + 1000h;
    EXPECT_EQ(access.login("token=wrong", kPeer, t0).outcome, ViewerAccess::Outcome::Refused);
    EXPECT_EQ(access.login("token=a", kPeer, t0).outcome, ViewerAccess::Outcome::Refused);
    const auto in = access.login(kForm, kPeer, t0);
    ASSERT_EQ(in.outcome, ViewerAccess::Outcome::Accepted);
    EXPECT_EQ(in.session.size(), 32u);
    const std::string cookie = "handd_session=" + in.session;
    EXPECT_TRUE(access.admitted(cookie, t0 + 1h));
    EXPECT_FALSE(access.admitted("handd_session=" + std::string(32, '0'), t0));
    EXPECT_FALSE(access.admitted("", t0));
    EXPECT_FALSE(access.admitted(cookie, t0 + ViewerAccess::kSessionLifetime));
    EXPECT_EQ(access.sessions(), 0u);
    // Two sessions differ.
    EXPECT_NE(access.login(kForm, kPeer, t0).session, access.login(kForm, kPeer, t0).session);

    // Wrong tokens are rate-limited (a window later than the two wrong ones above).
    const auto t1 = t0 + 1h;
    for (int i = 0; i < ViewerAccess::kMaxFailures; ++i)
        EXPECT_EQ(access.login("token=x", kPeer, t1).outcome, ViewerAccess::Outcome::Refused);
    // The limit holds the right token back too, until the window ends, but only from there:
    // another address signs in meanwhile.
    EXPECT_EQ(access.login(kForm, kPeer, t1 + 1s).outcome, ViewerAccess::Outcome::Limited);
    EXPECT_EQ(access.login(kForm, "192.0.2.8", t1 + 1s).outcome, ViewerAccess::Outcome::Accepted);
    EXPECT_EQ(access.login(kForm, kPeer, t1 + ViewerAccess::kFailureWindow).outcome,
              ViewerAccess::Outcome::Accepted);

    // Many addresses: each under its own limit, all of them together limited at
    // kMaxFailuresAll, then every address until the window ends.
    ViewerAccess crowd(kToken, false);
    const auto t2 = t0 + 2h;
    int refused = 0;
    for (int i = 0; i < ViewerAccess::kMaxFailuresAll; ++i) {
        const std::string peer = "198.51.100." + std::to_string(i);
        refused += crowd.login("token=x", peer, t2).outcome == ViewerAccess::Outcome::Refused;
    }
    EXPECT_EQ(refused, ViewerAccess::kMaxFailuresAll);
    EXPECT_EQ(crowd.login(kForm, "203.0.113.1", t2 + 1s).outcome, ViewerAccess::Outcome::Limited);
    EXPECT_EQ(crowd.login(kForm, "203.0.113.1", t2 + ViewerAccess::kFailureWindow).outcome,
              ViewerAccess::Outcome::Accepted);
    // The table of failing addresses stays bounded whatever their number, a window apart
    // (so the ceiling on all of them is never reached).
    for (std::size_t i = 0; i < 3 * ViewerAccess::kMaxTrackedPeers; ++i) {
        const auto at = t2 + 1h + (i / 50) * ViewerAccess::kFailureWindow;
        ASSERT_EQ(crowd.login("token=x", "10.0." + std::to_string(i), at).outcome,
                  ViewerAccess::Outcome::Refused);
        ASSERT_LE(crowd.trackedPeers(), ViewerAccess::kMaxTrackedPeers);
    }
    // One IPv6 /64 is one address to the limit; the next /64 is another.
    const unsigned char a[16] = {0x20, 0x01, 0x0d, 0xb8, 0, 1, 0, 2, 9, 9, 9, 9, 9, 9, 9, 9};
    unsigned char b[16];
    std::copy(a, a + 16, b);
    b[15] = 1;
    EXPECT_EQ(ViewerAccess::peerKey(a, 16), ViewerAccess::peerKey(b, 16));
    EXPECT_EQ(ViewerAccess::peerKey(a, 16), "2001:0db8:0001:0002::/64");
    b[7] = 3;
    EXPECT_NE(ViewerAccess::peerKey(a, 16), ViewerAccess::peerKey(b, 16));
    const unsigned char v4[4] = {192, 0, 2, 7};
    EXPECT_EQ(ViewerAccess::peerKey(v4, 4), kPeer);
    // Beyond kMaxSessions the oldest goes.
    ViewerAccess many(kToken, true);
    const std::string first = many.login(kForm, kPeer, t0).session;
    for (std::size_t i = 1; i <= ViewerAccess::kMaxSessions; ++i)
        ASSERT_EQ(many.login(kForm, kPeer, t0 + std::chrono::seconds(i)).outcome,
                  ViewerAccess::Outcome::Accepted);
    EXPECT_EQ(many.sessions(), ViewerAccess::kMaxSessions);
    EXPECT_FALSE(many.admitted("handd_session=" + first, t0 + 1h));
}

} // namespace
} // namespace handd::web
