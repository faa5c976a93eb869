// Listen/connect addresses ("tcp://HOST:PORT", "tls://HOST:PORT", "unix:PATH") and the defaults
// daemon and clients share.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace handd::wire {

inline constexpr std::uint16_t kDefaultTcpPort = 7464;
inline constexpr std::string_view kDefaultTcpHost = "127.0.0.1";

struct Endpoint {
    enum Kind { Tcp, Unix } kind = Tcp;
    std::string host;       // Tcp
    std::uint16_t port = 0; // Tcp
    std::string path;       // Unix
    bool tls = false;       // Tcp: "tls://", TLS over the TCP connection

    // "tcp://HOST:PORT", "tcp://[v6]:PORT", "tls://HOST:PORT" (also "tls://[v6]:PORT"),
    // "unix:PATH" (also "unix://PATH").
    // Throws std::invalid_argument naming the bad part.
    static Endpoint parse(std::string_view text);
    static Endpoint tcp(std::string host, std::uint16_t port);
    static Endpoint unix(std::string path);

    std::string toString() const;
};

// $RUNTIME_DIRECTORY/handd.sock, else $XDG_RUNTIME_DIR/handd.sock, else /run/handd/handd.sock.
std::string defaultUnixSocketPath();

// tcp://127.0.0.1:7464, the default every client connects to.
Endpoint defaultTcpEndpoint();

} // namespace handd::wire
