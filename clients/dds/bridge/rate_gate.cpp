// The per-topic rate schedule.
#include "clients/dds/bridge/rate_gate.hpp"

#include <cmath>

namespace handd::dds {

void RateGate::configure(double rate_hz, double tick_rate_hz) {
    period_ns_ = rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / rate_hz)) : 0;
    tolerance_ns_ =
        tick_rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(0.25e9 / tick_rate_hz)) : 0;
    next_ns_ = 0;
}

bool RateGate::due(std::int64_t tick_ns) {
    if (period_ns_ == 0)
        return true;
    if (next_ns_ != 0 && tick_ns + tolerance_ns_ < next_ns_)
        return false;
    // On schedule: the next one a period after this one was due; behind by more than a
    // period (a gap in the frames, a restart): a period after this tick.
    next_ns_ = (next_ns_ != 0 && tick_ns - next_ns_ < period_ns_) ? next_ns_ + period_ns_
                                                                  : tick_ns + period_ns_;
    return true;
}

} // namespace handd::dds
