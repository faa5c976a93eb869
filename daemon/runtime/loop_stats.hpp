// The loop's figures over windows of ticks: rate, wake-up lateness, missed deadlines, devices.
#pragma once

#include <array>
#include <cstdint>

#include "daemon/runtime/jitter_histogram.hpp"
#include "daemon/runtime/loop_snapshot.hpp"
#include "daemon/runtime/tick_source.hpp"
#include "model/model.hpp"

namespace handd::runtime {

// Loop thread only. The first window is 100 ms, so that a status asked for right after start
// already sees the devices; every later one is 1 s. Rates are per second whatever the length.
class LoopStats {
public:
    void start(std::int64_t now_ns);
    void woke(std::int64_t late_ns); // every tick, before it runs
    void skipped(std::uint64_t n) { missed_ += n; }
    // After a tick: true when its window is over (then close() it).
    bool ticked(std::int64_t now_ns);
    // The figures of the window just over, into `s`; starts the next window.
    // `source`: each hand's device counts; `last`: the latest tick's samples.
    void close(std::int64_t now_ns, std::uint64_t ticks, const TickSource& source,
               const TickInputs& last, LoopSnapshot& s);

private:
    JitterHistogram jitter_;
    double lateness_sum_ns_ = 0.0;
    std::uint64_t missed_ = 0;
    std::uint64_t window_ticks_ = 0;
    std::int64_t window_start_ns_ = 0;
    bool first_window_ = true;
    // Sample counts at the window's start, per hand.
    std::array<std::uint64_t, kSnapshotHands> window_glove_samples_{};
    std::array<std::uint64_t, kSnapshotHands> window_tracker_samples_{};
};

// The model's part of a snapshot: sensors per state, the first object, the grasp.
void describeResult(const model::TickResult& result, LoopSnapshot& s);

} // namespace handd::runtime
