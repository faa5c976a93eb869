// When a device's sample no longer stands for the device: the rule behind SampleTiming.stale.
#include "daemon/runtime/stale_rule.hpp"

#include <algorithm>

namespace handd::runtime {

bool StaleRule::stale(std::uint64_t seq, std::int64_t sample_ns, bool streaming,
                      std::int64_t now_ns) {
    if (seq == 0)
        return true;
    if (seq > last_seq_) {
        // Per-sample interval, so that a loop slower than the device (which skips samples)
        // still measures the device's period. A gap beyond the ceiling is an outage, not
        // the device's rate: it does not enter the average.
        if (last_seq_ != 0 && sample_ns > last_ns_) {
            const double interval =
                static_cast<double>(sample_ns - last_ns_) / static_cast<double>(seq - last_seq_);
            if (sample_ns - last_ns_ <= kCeilingNs)
                period_ns_ =
                    period_ns_ == 0.0 ? interval : period_ns_ + (interval - period_ns_) / 8.0;
        }
        last_seq_ = seq;
        last_ns_ = sample_ns;
    } else if (seq < last_seq_) {
        // A device that numbers again from 1 (a new recording, a restarted driver).
        last_seq_ = seq;
        last_ns_ = sample_ns;
    }
    return !streaming || now_ns - sample_ns > staleAfterNs();
}

std::int64_t StaleRule::staleAfterNs() const {
    if (period_ns_ <= 0.0)
        return kCeilingNs;
    return std::clamp(static_cast<std::int64_t>(kPeriods * period_ns_), kFloorNs, kCeilingNs);
}

} // namespace handd::runtime
