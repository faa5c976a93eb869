// The overlay's figures, counted as frames and events arrive.
#include "clients/handview/stream/frame_stats.hpp"

#include <cstdio>

namespace handd::view {

namespace {

constexpr std::int64_t kWindowNs = 1'000'000'000;
constexpr std::int64_t kLostAfterNs = 500'000'000; // the daemon's own "lost" threshold
constexpr double kLatencySmoothing = 0.1;

std::string msText(double ms) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f ms", ms);
    return buf;
}

} // namespace

void FrameStats::reset() {
    window_.clear();
    last_seq_.reset();
    latency_ms_.reset();
    latency_offset_ns_.reset();
}

void FrameStats::onFrame(const v1::Frame& f, std::int64_t received_ns, std::uint32_t decimation,
                         std::optional<std::int64_t> offset_ns) {
    if (last_seq_ && f.seq() > *last_seq_) {
        const std::uint64_t step = decimation == 0 ? 1 : decimation;
        const std::uint64_t missing = (f.seq() - *last_seq_) / step;
        if (missing > 1)
            conflated_ += missing - 1;
    }
    last_seq_ = f.seq();
    window_.push_back({f.seq(), f.tick_monotonic_ns(), received_ns});
    while (window_.size() > 2 && received_ns - window_.front().received_ns > kWindowNs)
        window_.pop_front();
    if (offset_ns) {
        const double ms =
            static_cast<double>(received_ns + *offset_ns - f.tick_monotonic_ns()) / 1e6;
        if (latency_offset_ns_ != offset_ns)
            latency_ms_.reset();
        latency_offset_ns_ = offset_ns;
        latency_ms_ = latency_ms_ ? *latency_ms_ + kLatencySmoothing * (ms - *latency_ms_) : ms;
    }
    const std::pair<int, const v1::SampleTiming*> timings[] = {
        {v1::DEVICE_ROLE_GLOVE, &f.glove()}, {v1::DEVICE_ROLE_TRACKER, &f.tracker()}};
    for (const auto& [role, t] : timings) {
        auto& d = devices_[role];
        d.valid = t->valid();
        d.age_ns = t->age_ns();
    }
}

void FrameStats::onEvent(const v1::Event& e) {
    if (e.has_frames_dropped())
        dropped_ += e.frames_dropped().count();
    if (e.has_device()) {
        auto& d = devices_[e.device().role()];
        d.from_event = true;
        d.connected = e.device().connected();
        d.spec = e.device().spec();
        d.message = e.device().message();
    }
}

double FrameStats::tickHz() const {
    if (window_.size() < 2)
        return 0.0;
    const double span = static_cast<double>(window_.back().tick_ns - window_.front().tick_ns);
    return span > 0.0 ? static_cast<double>(window_.back().seq - window_.front().seq) * 1e9 / span
                      : 0.0;
}

double FrameStats::frameHz() const {
    if (window_.size() < 2)
        return 0.0;
    const double span =
        static_cast<double>(window_.back().received_ns - window_.front().received_ns);
    return span > 0.0 ? static_cast<double>(window_.size() - 1) * 1e9 / span : 0.0;
}

std::vector<DeviceLine> FrameStats::devices() const {
    std::vector<DeviceLine> out;
    for (const auto& [role, d] : devices_) {
        DeviceLine line;
        line.role = role == v1::DEVICE_ROLE_GLOVE     ? "glove"
                    : role == v1::DEVICE_ROLE_TRACKER ? "tracker"
                                                      : "device " + std::to_string(role);
        const bool fresh = d.valid && d.age_ns < kLostAfterNs;
        if (d.from_event && !d.connected) {
            line.ok = false;
            line.detail = d.message.empty() ? d.spec : d.spec + " " + d.message;
        } else if (!d.valid) {
            line.ok = false;
            line.detail = "no sample yet";
        } else {
            line.ok = fresh;
            line.detail = "sample age " + msText(static_cast<double>(d.age_ns) / 1e6);
            if (!d.spec.empty())
                line.detail += "  " + d.spec;
        }
        out.push_back(std::move(line));
    }
    return out;
}

} // namespace handd::view
