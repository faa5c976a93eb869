// Whether a topic of a given rate is due at a tick, by the tick's own time (not the host's).
#pragma once

#include <cstdint>

namespace handd::dds {

class RateGate {
public:
    // `rate_hz` 0: every tick. `tick_rate_hz`: the daemon's, for the tolerance (0: unknown).
    void configure(double rate_hz, double tick_rate_hz);
    // Due at a tick of time `tick_ns` (CLOCK_MONOTONIC): yes once its period has passed since
    // the last one due, within a quarter tick, so a 100 Hz topic of a 1 kHz loop is every
    // 10th tick whatever the ticks' jitter. After a gap it starts again from the tick.
    bool due(std::int64_t tick_ns);
    void reset() { next_ns_ = 0; }

private:
    std::int64_t period_ns_ = 0;
    std::int64_t tolerance_ns_ = 0;
    std::int64_t next_ns_ = 0;
};

} // namespace handd::dds
