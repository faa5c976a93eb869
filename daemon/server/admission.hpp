// Who may hold a session: overall, TCP and Unix budgets, per-peer limits, own-uid reserve.
#pragma once

#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "daemon/server/server_config.hpp"

namespace handd::server {

// A peer as the limits see it: its IP address (TCP) or uid (Unix).
struct PeerKey {
    bool unix_peer = false;
    std::string key;       // "127.0.0.1", "uid 1000"
    bool own = false;      // a Unix peer with the daemon's uid or root: may use the reserve
    bool loopback = false; // a TCP peer on 127/8 or ::1 (the read token's "beyond loopback")
};

// Refused connections that may still be told why (a Goodbye, then its linger, holding a
// descriptor each), outside max_clients; beyond them a refused connection is closed at once
// unanswered, so a connect flood cannot take the descriptors max_clients was given
// (daemon/app/file_limit.hpp counts these).
inline constexpr std::size_t kMaxRefusing = 16;

// Thread-safe: the acceptor admits, any shard releases.
class Admission {
public:
    explicit Admission(const ServerConfig& config);

    // Takes a slot, or says why not (for the Goodbye text).
    std::optional<std::string> admit(const PeerKey& peer);
    void release(const PeerKey& peer);
    // A refused connection's Goodbye: false when kMaxRefusing are already being told.
    bool startRefusal();
    void endRefusal();

    std::size_t total() const;

private:
    std::size_t max_clients_, max_tcp_, max_unix_, reserved_, per_peer_;
    mutable std::mutex mutex_;
    std::size_t total_ = 0, tcp_ = 0, unix_ = 0, refusing_ = 0;
    std::map<std::string, std::size_t> per_peer_count_;
};

} // namespace handd::server
