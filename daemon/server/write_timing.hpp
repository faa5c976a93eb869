// How long after its tick each frame's writes were done: the daemon's own part of an age.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>

namespace handd::server {

// Written by one io thread (record), read by any thread (last). Per-second windows by the
// clock the samples carry, so a window closes at the first frame written after it ends.
class WriteTiming {
public:
    struct Window {
        std::uint64_t frames = 0; // 0: no frame written in the last window (no client)
        std::int64_t p50_ns = 0, p99_ns = 0, max_ns = 0;
        std::int64_t end_ns = 0; // CLOCK_MONOTONIC when it closed
    };

    static constexpr std::int64_t kWindowNs = 1'000'000'000;
    // 1 µs buckets up to 20 ms; a later frame counts in the last one, and max stays exact.
    static constexpr std::size_t kBuckets = 20'000;
    static constexpr std::int64_t kBucketNs = 1'000;

    // A frame of tick `tick_ns` whose writes were all issued by `done_ns` (CLOCK_MONOTONIC).
    void record(std::int64_t tick_ns, std::int64_t done_ns);
    // The last closed window; none (frames 0) if it closed over two windows before `now_ns`,
    // since a window closes only when a frame is written (the clients may all be gone).
    Window last(std::int64_t now_ns) const;

private:
    void close(std::int64_t now_ns);

    std::array<std::uint32_t, kBuckets> counts_{};
    std::uint64_t frames_ = 0;
    std::int64_t max_ns_ = 0;
    std::int64_t window_start_ns_ = -1;
    mutable std::mutex last_mutex_; // taken once a second by the io thread, and by readers
    Window last_;
};

} // namespace handd::server
