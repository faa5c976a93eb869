// The loop's figures over windows of ticks: rate, wake-up lateness, missed deadlines, devices.
#include "daemon/runtime/loop_stats.hpp"

#include <algorithm>

namespace handd::runtime {

static_assert(kSnapshotHands == model::kMaxHands);

void LoopStats::start(std::int64_t now_ns) {
    window_start_ns_ = now_ns;
}

void LoopStats::woke(std::int64_t late_ns) {
    jitter_.add(late_ns);
    lateness_sum_ns_ += static_cast<double>(late_ns);
}

bool LoopStats::ticked(std::int64_t now_ns) {
    ++window_ticks_;
    const std::int64_t window_ns = first_window_ ? 100'000'000 : 1'000'000'000;
    return now_ns - window_start_ns_ >= window_ns;
}

void LoopStats::close(std::int64_t now_ns, std::uint64_t ticks, const TickSource& source,
                      const TickInputs& last, LoopSnapshot& s) {
    const double window_s = static_cast<double>(now_ns - window_start_ns_) * 1e-9;
    auto perSecond = [window_s](std::uint64_t n) {
        return window_s > 0 ? static_cast<double>(n) / window_s : 0.0;
    };
    s.measured_rate_hz = perSecond(window_ticks_);
    s.jitter_p99_ns = jitter_.percentileNs(0.99);
    s.jitter_max_ns = jitter_.maxNs();
    s.jitter_mean_ns =
        jitter_.count() ? lateness_sum_ns_ / static_cast<double>(jitter_.count()) : 0.0;
    s.ticks = ticks;
    s.missed = missed_;
    s.hand_count = source.handCount();
    for (int h = 0; h < s.hand_count; ++h) {
        const auto k = static_cast<std::size_t>(h);
        const std::uint64_t gloves = source.glove(h).samples;
        const std::uint64_t trackers = source.tracker(h).samples;
        const HandInputs& in = last.hands[k];
        DeviceSnapshot& g = s.hands[k].glove;
        DeviceSnapshot& t = s.hands[k].tracker;
        g.samples = gloves;
        t.samples = trackers;
        g.rate_hz = perSecond(gloves - window_glove_samples_[k]);
        t.rate_hz = perSecond(trackers - window_tracker_samples_[k]);
        g.age_ns = in.glove.seq ? now_ns - in.glove.device_time_ns : -1;
        t.age_ns = in.tracker.seq ? now_ns - in.tracker.device_time_ns : -1;
        window_glove_samples_[k] = gloves;
        window_tracker_samples_[k] = trackers;
    }
    jitter_.clear();
    lateness_sum_ns_ = 0.0;
    window_ticks_ = 0;
    window_start_ns_ = now_ns;
    first_window_ = false;
}

void describeResult(const model::TickResult& result, LoopSnapshot& s) {
    s.sensor_states = {0, 0, 0};
    for (int h = 0; h < result.hand_count; ++h) {
        const model::HandResult& hand = result.hands[static_cast<std::size_t>(h)];
        for (int i = 0; i < hand.sensor_count; ++i)
            ++s.sensor_states[static_cast<std::size_t>(
                hand.sensors[static_cast<std::size_t>(i)].state)];
    }
    s.has_object = !result.objects.empty();
    s.grasp_state = 0;
    if (!s.has_object)
        return;
    const auto& o = result.objects.front();
    s.object_id = o.id;
    const auto& p = o.world_from_object;
    s.object_position = {p.position.x, p.position.y, p.position.z};
    for (const auto& object : result.objects)
        s.grasp_state = std::max(s.grasp_state, static_cast<int>(object.grasp));
}

} // namespace handd::runtime
