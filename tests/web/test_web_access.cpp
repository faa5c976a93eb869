// The viewer token's sessions without a network: the form and cookie parsing, the bounded
// session table, the session lifetime, and the rate limit on wrong tokens. Two tests only:
// CTest starts the test binary for each, which costs more than these checks.
#include <gtest/gtest.h>

#include "clients/web/core/viewer_access.hpp"

namespace handd::web {
namespace {

using namespace std::chrono_literals;
constexpr const char* kToken = "a+b/c=d%e 0123456789abcdef";
// kToken as a form field: '+' is a space there, so the token's own '+' is escaped.
constexpr const char* kForm = "other=1&token=a%2Bb%2Fc%3Dd%25e+0123456789abcdef";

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
    EXPECT_EQ(access.login("token=wrong", t0).outcome, ViewerAccess::Outcome::Refused);
    EXPECT_EQ(access.login("token=a", t0).outcome, ViewerAccess::Outcome::Refused);
    const auto in = access.login(kForm, t0);
    ASSERT_EQ(in.outcome, ViewerAccess::Outcome::Accepted);
    EXPECT_EQ(in.session.size(), 32u);
    const std::string cookie = "handd_session=" + in.session;
    EXPECT_TRUE(access.admitted(cookie, t0 + 1h));
    EXPECT_FALSE(access.admitted("handd_session=" + std::string(32, '0'), t0));
    EXPECT_FALSE(access.admitted("", t0));
    EXPECT_FALSE(access.admitted(cookie, t0 + ViewerAccess::kSessionLifetime));
    EXPECT_EQ(access.sessions(), 0u);
    // Two sessions differ.
    EXPECT_NE(access.login(kForm, t0).session, access.login(kForm, t0).session);

    // Wrong tokens are rate-limited (a window later than the two wrong ones above).
    const auto t1 = t0 + 1h;
    for (int i = 0; i < ViewerAccess::kMaxFailures; ++i)
        EXPECT_EQ(access.login("token=x", t1).outcome, ViewerAccess::Outcome::Refused);
    // The limit holds the right token back too, until the window ends.
    EXPECT_EQ(access.login(kForm, t1 + 1s).outcome, ViewerAccess::Outcome::Limited);
    EXPECT_EQ(access.login(kForm, t1 + ViewerAccess::kFailureWindow).outcome,
              ViewerAccess::Outcome::Accepted);
    // Beyond kMaxSessions the oldest goes.
    ViewerAccess many(kToken, true);
    const std::string first = many.login(kForm, t0).session;
    for (std::size_t i = 1; i <= ViewerAccess::kMaxSessions; ++i)
        ASSERT_EQ(many.login(kForm, t0 + std::chrono::seconds(i)).outcome,
                  ViewerAccess::Outcome::Accepted);
    EXPECT_EQ(many.sessions(), ViewerAccess::kMaxSessions);
    EXPECT_FALSE(many.admitted("handd_session=" + first, t0 + 1h));
}

} // namespace
} // namespace handd::web
