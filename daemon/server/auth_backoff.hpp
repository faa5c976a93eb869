// Failed Control authorisations per peer: how long to hold the next refusal, and when to log.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace handd::server {

// Shared by every session of every shard: a guesser gains nothing by reconnecting. A peer's
// record is forgotten after a quiet window; at most kMaxPeers are kept (the stalest go).
class AuthBackoff {
public:
    using Clock = std::chrono::steady_clock;

    AuthBackoff(int free_failures, std::chrono::milliseconds base_delay)
        : free_(free_failures)
        , base_(base_delay) {}

    struct Verdict {
        std::chrono::milliseconds delay{0}; // hold the refusal this long before answering
        bool log = false;                   // the first refusal of a window: log it
        std::uint64_t suppressed = 0;       // refusals since the last one logged
    };
    // One more refused Control from `peer`.
    Verdict refused(const std::string& peer, Clock::time_point now = Clock::now());

    static constexpr std::chrono::seconds kWindow{60};    // quiet this long: forgotten
    static constexpr std::chrono::seconds kLogWindow{10}; // one log line per peer per window
    static constexpr std::size_t kMaxPeers = 4096;
    static constexpr int kMaxDoublings = 4; // the delay grows to 16 times the base at most

private:
    struct Peer {
        std::uint64_t failures = 0;
        std::uint64_t since_log = 0;
        Clock::time_point last{};
        Clock::time_point logged{};
    };
    void evictStalest();

    int free_;
    std::chrono::milliseconds base_;
    std::mutex mutex_;
    std::map<std::string, Peer> peers_;
};

} // namespace handd::server
