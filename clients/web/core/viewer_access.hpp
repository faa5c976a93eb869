// The viewer token of the page and Foxglove clients: who needs it, the login that trades it for a
// session cookie, the bounded table of sessions, and the rate limit on wrong tokens.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>

namespace handd::web {

inline constexpr const char* kSessionCookie = "handd_session";

class ViewerAccess {
public:
    using Clock = std::chrono::steady_clock;
    static constexpr std::size_t kMaxSessions = 256;
    static constexpr std::chrono::hours kSessionLifetime{12};
    // Wrong tokens: at most kMaxFailures from one address (an IPv6 /64) in a window, then its
    // logins are refused until the window ends; other addresses still sign in. kMaxFailuresAll
    // from all addresses together bound the guessing of many, and then refuse every login.
    static constexpr int kMaxFailures = 5;
    static constexpr int kMaxFailuresAll = 100;
    static constexpr std::chrono::seconds kFailureWindow{10};
    // Addresses with wrong tokens: past this many, those whose window is over go. No more
    // stay: a live window holds a failure of this window of all or the last one, so there are
    // at most 2 * kMaxFailuresAll of them.
    static constexpr std::size_t kMaxTrackedPeers = 1024;
    static_assert(2 * kMaxFailuresAll < kMaxTrackedPeers);
    static constexpr std::size_t kMaxTokenBytes = 1024;

    // `token` empty: nobody needs one. Otherwise peers beyond loopback need it, and loopback
    // peers too with `require_on_loopback` (a gateway behind a proxy or a tunnel).
    ViewerAccess(std::string token, bool require_on_loopback);

    bool needed(bool peer_is_loopback) const {
        return !token_.empty() && (require_on_loopback_ || !peer_is_loopback);
    }
    // The request's Cookie header carries a session that is still live.
    bool admitted(std::string_view cookie_header, Clock::time_point now);

    enum class Outcome { Accepted, Refused, Limited };
    struct Login {
        Outcome outcome = Outcome::Refused;
        std::string session; // Accepted: the new session's id, the cookie's value
    };
    // `form`: an application/x-www-form-urlencoded body with the field `token`; `peer`: the
    // caller's peerKey().
    Login login(std::string_view form, std::string_view peer, Clock::time_point now);
    std::size_t sessions() const { return sessions_.size(); }
    std::size_t trackedPeers() const { return failures_.size(); }

    // Whom the limit counts as one: an IPv4 address, or an IPv6 address's /64, which one
    // subscriber usually holds whole. `bytes`: 4 or 16 of them, network order.
    static std::string peerKey(const unsigned char* bytes, std::size_t size);

    // The url-decoded value of field `name` of a form body ("" if absent or malformed).
    static std::string formField(std::string_view form, std::string_view name);
    // The value of cookie `name` in a Cookie header ("" if absent).
    static std::string_view cookie(std::string_view header, std::string_view name);

private:
    std::string token_;
    bool require_on_loopback_;
    struct Failures {
        Clock::time_point start{}; // of the window
        int count = 0;
    };
    // Restarts a window that is over.
    static void renew(Failures& f, Clock::time_point now);

    std::map<std::string, Clock::time_point> sessions_;     // id -> expiry
    std::map<std::string, Failures, std::less<>> failures_; // peer key -> its window
    Failures all_;
};

} // namespace handd::web
