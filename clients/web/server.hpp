// The gateway's network side: one port for HTTP (the page, three.js) and WebSockets that speak
// foxglove.websocket.v1, fed by the handd source. The only file that includes Boost.Beast.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "clients/web/core/static_files.hpp"

namespace handd::web {

// One peer's TLS handshakes in progress at most (a browser opens a handful at once).
inline constexpr std::size_t kHandshakesPerPeer = 16;

struct ServerOptions {
    std::string connect;      // handd's endpoint ("": the client library's default)
    std::string status_token; // handd's control token, for StatusRequest only
    std::string listen_address = "127.0.0.1";
    std::uint16_t listen_port = 8765; // 0: any free port (the URL printed says which)
    StaticRoots roots;
    // HTTP and WebSocket together, past their TLS handshake; beyond, closed at once.
    std::size_t max_connections = 4096;
    // TLS handshakes in progress, apart from max_connections (a TLS port only).
    std::size_t max_handshakes = 256;
    // One peer's connections, handshakes included (a peer: an IP address; on loopback, a local
    // uid); and of those at most kHandshakesPerPeer in a TLS handshake at once.
    std::size_t max_connections_per_peer = 64;
    // A WebSocket whose kernel send queue has not drained for this long, while it has a message
    // waiting, is dropped; so is one that sends nothing (not even a pong) for this long.
    std::chrono::seconds stall_timeout{10};
    // handd's read token (its read_token_file) and a tls:// endpoint's CA file.
    std::string read_token, tls_ca_file;
    // The gateway's own TLS (both or neither): HTTPS and WSS on the listen port.
    std::string tls_cert_file, tls_key_file;
    // From accept to the end of the TLS handshake: a peer that stops halfway frees its slot then.
    std::chrono::seconds tls_handshake_timeout{5};
    // The viewer token (empty: none): peers beyond loopback, and with require_viewer_token
    // every peer, sign in with it for a session cookie (docs/web.md, "The viewer token").
    std::string viewer_token;
    bool require_viewer_token = false;
    // Listening beyond loopback without a viewer token: refused unless this is set.
    bool allow_anonymous = false;
};

// Runs until SIGINT or SIGTERM; prints the URL once listening. Returns the exit status.
int runServer(const ServerOptions& options);

} // namespace handd::web
