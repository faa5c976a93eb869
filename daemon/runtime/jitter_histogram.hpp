// Histogram of wake-up lateness with 1 µs buckets, for p50/p99/max without allocating.
#pragma once

#include <array>
#include <cstdint>

namespace handd::runtime {

class JitterHistogram {
public:
    static constexpr int kBuckets = 20'000; // 1 µs each; later wake-ups land in the last

    void add(std::int64_t lateness_ns);
    void clear();

    std::uint64_t count() const { return count_; }
    std::int64_t maxNs() const { return max_ns_; }
    // Upper edge (ns, capped at the max) of the bucket holding the q-quantile sample;
    // 0 when empty. q in (0, 1].
    std::int64_t percentileNs(double q) const;

private:
    std::array<std::uint32_t, kBuckets> buckets_{};
    std::uint64_t count_ = 0;
    std::int64_t max_ns_ = 0;
};

} // namespace handd::runtime
