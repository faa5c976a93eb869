// Who may hold a session: overall, TCP and Unix budgets, per-peer limits, own-uid reserve.
#include "daemon/server/admission.hpp"

#include <algorithm>

namespace handd::server {

Admission::Admission(const ServerConfig& config)
    : max_clients_(config.max_clients)
    , max_tcp_(config.max_tcp_clients)
    , max_unix_(config.max_unix_clients)
    // At least one slot stays open to everyone (a reserve as large as the budget is a typo).
    , reserved_(
          std::min({config.own_uid_reserved, config.max_unix_clients - 1, config.max_clients - 1}))
    , per_peer_(config.max_clients_per_peer) {}

std::optional<std::string> Admission::admit(const PeerKey& peer) {
    std::lock_guard lock(mutex_);
    // Everyone but the daemon's own uid leaves the reserve free, so a flood from another
    // user or over TCP never locks handctl out.
    const std::size_t keep = peer.own ? 0 : reserved_;
    if (total_ + keep >= max_clients_)
        return "server full (" + std::to_string(max_clients_) + " clients)";
    if (peer.unix_peer && unix_ + keep >= max_unix_)
        return "server full (" + std::to_string(max_unix_) + " Unix-socket clients)";
    if (!peer.unix_peer && tcp_ >= max_tcp_)
        return "server full (" + std::to_string(max_tcp_) + " TCP clients)";
    std::size_t& mine = per_peer_count_[peer.key];
    if (!peer.own && mine >= per_peer_) {
        if (mine == 0)
            per_peer_count_.erase(peer.key);
        return "too many connections from " + peer.key + " (" + std::to_string(per_peer_) +
               " per peer)";
    }
    ++mine;
    ++total_;
    ++(peer.unix_peer ? unix_ : tcp_);
    return std::nullopt;
}

void Admission::release(const PeerKey& peer) {
    std::lock_guard lock(mutex_);
    auto it = per_peer_count_.find(peer.key);
    if (it == per_peer_count_.end())
        return; // never admitted
    if (--it->second == 0)
        per_peer_count_.erase(it);
    --total_;
    --(peer.unix_peer ? unix_ : tcp_);
}

bool Admission::startRefusal() {
    std::lock_guard lock(mutex_);
    if (refusing_ >= kMaxRefusing)
        return false;
    ++refusing_;
    return true;
}

void Admission::endRefusal() {
    std::lock_guard lock(mutex_);
    --refusing_;
}

std::size_t Admission::total() const {
    std::lock_guard lock(mutex_);
    return total_;
}

} // namespace handd::server
