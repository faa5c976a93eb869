// Minimum-RTT clock offset over the last pings.
#include "clients/handview/stream/clock_offset.hpp"

namespace handd::view {

void ClockOffset::add(std::int64_t t0, std::int64_t server, std::int64_t t1) {
    if (t1 < t0)
        return; // not a round trip of this clock
    samples_.push_back({server - t0 / 2 - t1 / 2 - ((t0 % 2 + t1 % 2) / 2), t1 - t0});
    if (samples_.size() > kKeep)
        samples_.pop_front();
}

const ClockOffset::Sample* ClockOffset::best() const {
    const Sample* b = nullptr;
    for (const auto& s : samples_)
        if (b == nullptr || s.rtt < b->rtt)
            b = &s;
    return b;
}

std::optional<std::int64_t> ClockOffset::offsetNs() const {
    const Sample* b = best();
    return b ? std::optional<std::int64_t>(b->offset) : std::nullopt;
}

std::optional<std::int64_t> ClockOffset::rttNs() const {
    const Sample* b = best();
    return b ? std::optional<std::int64_t>(b->rtt) : std::nullopt;
}

} // namespace handd::view
