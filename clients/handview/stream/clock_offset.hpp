// NTP-style offset between the client's and the daemon's monotonic clocks from Ping/Pong.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace handd::view {

class ClockOffset {
public:
    // One round trip: sent at client time t0, answered at server time `server`, received at
    // client time t1 (all ns).
    void add(std::int64_t t0, std::int64_t server, std::int64_t t1);
    // server - client, from the recent round trip with the smallest RTT (the one least
    // delayed by queueing on either side); nullopt before the first Pong.
    std::optional<std::int64_t> offsetNs() const;
    std::optional<std::int64_t> rttNs() const;
    void clear() { samples_.clear(); }

private:
    struct Sample {
        std::int64_t offset, rtt;
    };
    static constexpr std::size_t kKeep = 16;
    std::deque<Sample> samples_;
    const Sample* best() const;
};

} // namespace handd::view
