// Failed Control authorisations per peer: how long to hold the next refusal, and when to log.
#include "daemon/server/auth_backoff.hpp"

#include <algorithm>

namespace handd::server {

AuthBackoff::Verdict AuthBackoff::refused(const std::string& peer, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    auto it = peers_.find(peer);
    if (it == peers_.end()) {
        if (peers_.size() >= kMaxPeers)
            evictStalest();
        it = peers_.emplace(peer, Peer{}).first;
    }
    Peer& p = it->second;
    if (p.failures > 0 && now - p.last > kWindow)
        p.failures = 0; // the count of refusals not yet reported stays
    ++p.failures;
    p.last = now;
    Verdict v;
    // One log line per peer and window: the first refusal, then one carrying the count of
    // those in between.
    if (p.failures == 1 || now - p.logged >= kLogWindow) {
        v.log = true;
        v.suppressed = p.since_log;
        p.since_log = 0;
        p.logged = now;
    } else {
        ++p.since_log;
    }
    const auto over = static_cast<std::int64_t>(p.failures) - free_;
    if (over > 0) {
        const int doublings = static_cast<int>(std::min<std::int64_t>(over - 1, kMaxDoublings));
        v.delay = base_ * (1 << doublings);
    }
    return v;
}

void AuthBackoff::evictStalest() {
    auto stalest = std::min_element(peers_.begin(), peers_.end(), [](const auto& a, const auto& b) {
        return a.second.last < b.second.last;
    });
    if (stalest != peers_.end())
        peers_.erase(stalest);
}

} // namespace handd::server
