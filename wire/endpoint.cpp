// Endpoint parsing/printing and the default socket locations.
#include "wire/endpoint.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>

namespace handd::wire {

namespace {

std::uint16_t parsePort(std::string_view text, std::string_view whole) {
    unsigned value = 0;
    const auto* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc{} || ptr != end || value > 65535)
        throw std::invalid_argument("endpoint '" + std::string(whole) + "': bad port '" +
                                    std::string(text) + "' (want 0..65535)");
    return static_cast<std::uint16_t>(value);
}

} // namespace

Endpoint Endpoint::tcp(std::string host, std::uint16_t port) {
    Endpoint e;
    e.kind = Tcp;
    e.host = std::move(host);
    e.port = port;
    return e;
}

Endpoint Endpoint::unix(std::string path) {
    Endpoint e;
    e.kind = Unix;
    e.path = std::move(path);
    return e;
}

Endpoint Endpoint::parse(std::string_view text) {
    const bool tls = text.starts_with("tls://");
    if (text.starts_with("tcp://") || tls) {
        const std::string scheme(text.substr(0, 6));
        std::string_view rest = text.substr(6);
        std::string host;
        std::string_view port;
        if (rest.starts_with('[')) {
            // Bracketed IPv6 literal, as in URLs.
            const auto close = rest.find(']');
            if (close == std::string_view::npos || close + 1 >= rest.size() ||
                rest[close + 1] != ':')
                throw std::invalid_argument("endpoint '" + std::string(text) + "': want " + scheme +
                                            "[ADDRESS]:PORT");
            host = std::string(rest.substr(1, close - 1));
            port = rest.substr(close + 2);
        } else {
            const auto colon = rest.rfind(':');
            if (colon == std::string_view::npos)
                throw std::invalid_argument("endpoint '" + std::string(text) +
                                            "': missing ':PORT' (want " + scheme + "HOST:PORT)");
            host = std::string(rest.substr(0, colon));
            port = rest.substr(colon + 1);
        }
        if (host.empty())
            throw std::invalid_argument("endpoint '" + std::string(text) + "': empty host");
        Endpoint e = tcp(std::move(host), parsePort(port, text));
        e.tls = tls;
        return e;
    }
    for (std::string_view prefix : {std::string_view("unix://"), std::string_view("unix:")}) {
        if (text.starts_with(prefix)) {
            std::string_view path = text.substr(prefix.size());
            if (path.empty())
                throw std::invalid_argument("endpoint '" + std::string(text) +
                                            "': empty socket path (want unix:PATH)");
            // sockaddr_un.sun_path is 108 bytes including the terminator.
            if (path.size() > 107)
                throw std::invalid_argument("endpoint '" + std::string(text) +
                                            "': socket path longer than 107 bytes");
            return unix(std::string(path));
        }
    }
    throw std::invalid_argument("endpoint '" + std::string(text) +
                                "': want tcp://HOST:PORT, tls://HOST:PORT or unix:PATH");
}

std::string Endpoint::toString() const {
    if (kind == Unix)
        return "unix:" + path;
    const char* scheme = tls ? "tls://" : "tcp://";
    if (host.find(':') != std::string::npos)
        return scheme + ("[" + host + "]:") + std::to_string(port);
    return scheme + host + ":" + std::to_string(port);
}

std::string defaultUnixSocketPath() {
    for (const char* var : {"RUNTIME_DIRECTORY", "XDG_RUNTIME_DIR"}) {
        const char* dir = std::getenv(var);
        if (dir != nullptr && *dir != '\0') {
            // systemd may pass several RUNTIME_DIRECTORY entries separated by ':'.
            std::string_view first(dir);
            first = first.substr(0, first.find(':'));
            return std::string(first) + "/handd.sock";
        }
    }
    return "/run/handd/handd.sock";
}

Endpoint defaultTcpEndpoint() {
    return Endpoint::tcp(std::string(kDefaultTcpHost), kDefaultTcpPort);
}

} // namespace handd::wire
