// Histogram of wake-up lateness with 1 µs buckets, for p50/p99/max without allocating.
#include "daemon/runtime/jitter_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace handd::runtime {

void JitterHistogram::add(std::int64_t lateness_ns) {
    lateness_ns = std::max<std::int64_t>(lateness_ns, 0);
    const auto bucket = std::min<std::int64_t>(lateness_ns / 1000, kBuckets - 1);
    ++buckets_[static_cast<std::size_t>(bucket)];
    ++count_;
    max_ns_ = std::max(max_ns_, lateness_ns);
}

void JitterHistogram::clear() {
    buckets_.fill(0);
    count_ = 0;
    max_ns_ = 0;
}

std::int64_t JitterHistogram::percentileNs(double q) const {
    if (count_ == 0)
        return 0;
    // Rank of the q-quantile sample, 1-based: the smallest rank covering q of the samples.
    const auto rank =
        static_cast<std::uint64_t>(std::max(1.0, std::ceil(q * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBuckets; ++i) {
        seen += buckets_[static_cast<std::size_t>(i)];
        if (seen >= rank)
            // The bucket's upper edge, but never above the largest sample seen; the last
            // bucket is open-ended, so there the max is the only honest answer.
            return i == kBuckets - 1 ? max_ns_ : std::min(std::int64_t{i + 1} * 1000, max_ns_);
    }
    return max_ns_;
}

} // namespace handd::runtime
