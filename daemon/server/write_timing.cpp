// Per-second percentiles of how long after its tick each frame's writes were done.
#include "daemon/server/write_timing.hpp"

#include <algorithm>

namespace handd::server {

void WriteTiming::record(std::int64_t tick_ns, std::int64_t done_ns) {
    if (window_start_ns_ < 0)
        window_start_ns_ = done_ns;
    else if (done_ns - window_start_ns_ >= kWindowNs)
        close(done_ns);
    // A replayed frame's tick may be from another run's clock: no age, not counted.
    const std::int64_t age = done_ns - tick_ns;
    if (age < 0 || age > 3'600'000'000'000)
        return;
    const auto bucket = std::min<std::int64_t>(age / kBucketNs, kBuckets - 1);
    ++counts_[static_cast<std::size_t>(bucket)];
    ++frames_;
    max_ns_ = std::max(max_ns_, age);
}

// The bucket holding the q-th sample, reported at its upper edge: never below the truth.
void WriteTiming::close(std::int64_t now_ns) {
    Window w;
    w.end_ns = now_ns;
    w.frames = frames_;
    w.max_ns = max_ns_;
    if (frames_ > 0) {
        const auto rank = [&](double q) {
            return static_cast<std::uint64_t>(q * static_cast<double>(frames_ - 1)) + 1;
        };
        const std::uint64_t r50 = rank(0.50), r99 = rank(0.99);
        std::uint64_t seen = 0;
        for (std::size_t b = 0; b < kBuckets && seen < r99; ++b) {
            const std::uint64_t before = seen;
            seen += counts_[b];
            const auto edge = std::min(static_cast<std::int64_t>(b + 1) * kBucketNs, max_ns_);
            if (before < r50 && seen >= r50)
                w.p50_ns = edge;
            if (before < r99 && seen >= r99)
                w.p99_ns = edge;
        }
    }
    counts_.fill(0);
    frames_ = 0;
    max_ns_ = 0;
    window_start_ns_ = now_ns;
    std::lock_guard lock(last_mutex_);
    last_ = w;
}

WriteTiming::Window WriteTiming::last(std::int64_t now_ns) const {
    std::lock_guard lock(last_mutex_);
    return now_ns - last_.end_ns > 2 * kWindowNs ? Window{} : last_;
}

} // namespace handd::server
