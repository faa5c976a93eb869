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
    // Wrong tokens: at most kMaxFailures in a window, then every login is refused until it ends.
    static constexpr int kMaxFailures = 5;
    static constexpr std::chrono::seconds kFailureWindow{10};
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
    // `form`: an application/x-www-form-urlencoded body with the field `token`.
    Login login(std::string_view form, Clock::time_point now);
    std::size_t sessions() const { return sessions_.size(); }

    // The url-decoded value of field `name` of a form body ("" if absent or malformed).
    static std::string formField(std::string_view form, std::string_view name);
    // The value of cookie `name` in a Cookie header ("" if absent).
    static std::string_view cookie(std::string_view header, std::string_view name);

private:
    std::string token_;
    bool require_on_loopback_;
    std::map<std::string, Clock::time_point> sessions_; // id -> expiry
    Clock::time_point window_start_{};
    int failures_ = 0;
};

} // namespace handd::web
