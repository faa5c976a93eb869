// Viewer sessions: tokens compared in constant time, ids from the kernel's random source.
#include "clients/web/core/viewer_access.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include <sys/random.h>

namespace handd::web {

namespace {

// Equal without an early exit, so the time taken says nothing of where the first difference is.
bool sameSecret(std::string_view a, std::string_view b) {
    unsigned diff = a.size() == b.size() ? 0u : 1u;
    for (std::size_t i = 0; i < a.size(); ++i)
        diff |=
            static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    return diff == 0;
}

std::string randomId() {
    unsigned char bytes[16];
    std::size_t got = 0;
    while (got < sizeof bytes) {
        const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
        if (n <= 0)
            throw std::runtime_error("getrandom failed");
        got += static_cast<std::size_t>(n);
    }
    static const char hex[] = "0123456789abcdef";
    std::string id;
    for (const unsigned char b : bytes)
        id += hex[b >> 4], id += hex[b & 15];
    return id;
}

int hexValue(char c) {
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    return s;
}

} // namespace

ViewerAccess::ViewerAccess(std::string token, bool require_on_loopback)
    : token_(std::move(token))
    , require_on_loopback_(require_on_loopback) {}

std::string_view ViewerAccess::cookie(std::string_view header, std::string_view name) {
    while (!header.empty()) {
        const auto semi = header.find(';');
        const std::string_view pair = trim(header.substr(0, semi));
        header = semi == std::string_view::npos ? std::string_view() : header.substr(semi + 1);
        const auto eq = pair.find('=');
        if (eq != std::string_view::npos && trim(pair.substr(0, eq)) == name)
            return trim(pair.substr(eq + 1));
    }
    return {};
}

std::string ViewerAccess::formField(std::string_view form, std::string_view name) {
    while (!form.empty()) {
        const auto amp = form.find('&');
        const std::string_view pair = form.substr(0, amp);
        form = amp == std::string_view::npos ? std::string_view() : form.substr(amp + 1);
        const auto eq = pair.find('=');
        if (eq == std::string_view::npos || pair.substr(0, eq) != name)
            continue;
        std::string value;
        const std::string_view raw = pair.substr(eq + 1);
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] == '+') {
                value += ' ';
            } else if (raw[i] == '%') {
                if (i + 2 >= raw.size())
                    return {};
                const int hi = hexValue(raw[i + 1]), lo = hexValue(raw[i + 2]);
                if (hi < 0 || lo < 0)
                    return {};
                value += static_cast<char>(hi * 16 + lo);
                i += 2;
            } else {
                value += raw[i];
            }
        }
        return value;
    }
    return {};
}

bool ViewerAccess::admitted(std::string_view cookie_header, Clock::time_point now) {
    const std::string_view id = cookie(cookie_header, kSessionCookie);
    if (id.empty())
        return false;
    const auto it = sessions_.find(std::string(id));
    if (it == sessions_.end())
        return false;
    if (it->second <= now) {
        sessions_.erase(it);
        return false;
    }
    return true;
}

void ViewerAccess::renew(Failures& f, Clock::time_point now) {
    if (now - f.start >= kFailureWindow)
        f = Failures{now, 0};
}

std::string ViewerAccess::peerKey(const unsigned char* bytes, std::size_t size) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string key;
    if (size == 4) {
        for (std::size_t i = 0; i < 4; ++i)
            key += (i > 0 ? "." : "") + std::to_string(bytes[i]);
        return key;
    }
    // The first 8 bytes in hex, then /64: one key for the whole prefix.
    for (std::size_t i = 0; i < 8 && i < size; ++i) {
        key += kHex[bytes[i] >> 4];
        key += kHex[bytes[i] & 0xf];
        if (i % 2 == 1)
            key += ':';
    }
    return key + ":/64";
}

ViewerAccess::Login ViewerAccess::login(std::string_view form, std::string_view peer,
                                        Clock::time_point now) {
    renew(all_, now);
    auto mine = failures_.find(peer);
    if (mine != failures_.end()) {
        renew(mine->second, now);
        if (mine->second.count == 0) {
            failures_.erase(mine);
            mine = failures_.end();
        }
    }
    if (all_.count >= kMaxFailuresAll ||
        (mine != failures_.end() && mine->second.count >= kMaxFailures))
        return {Outcome::Limited, {}};
    std::string given = formField(form, "token");
    while (!given.empty() && (given.back() == '\n' || given.back() == '\r' || given.back() == ' '))
        given.pop_back();
    if (token_.empty() || given.size() > kMaxTokenBytes || !sameSecret(given, token_)) {
        ++all_.count;
        if (mine == failures_.end()) {
            if (failures_.size() >= kMaxTrackedPeers) {
                std::erase_if(failures_, [now](const auto& f) {
                    return now - f.second.start >= kFailureWindow;
                });
            }
            mine = failures_.emplace(std::string(peer), Failures{now, 0}).first;
        }
        ++mine->second.count;
        return {Outcome::Refused, {}};
    }
    std::erase_if(sessions_, [now](const auto& s) { return s.second <= now; });
    if (sessions_.size() >= kMaxSessions)
        sessions_.erase(
            std::min_element(sessions_.begin(), sessions_.end(),
                             [](const auto& a, const auto& b) { return a.second < b.second; }));
    Login result{Outcome::Accepted, randomId()};
    sessions_[result.session] = now + kSessionLifetime;
    return result;
}

} // namespace handd::web
