// Per-client measurements of one run, and the percentiles and rates merged from them.
#include "tests/bench/load/stats.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <ctime>

namespace handd::load {

double processCpuSeconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

std::int64_t monotonicNs() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void ClientStats::record(const Scanned& m, std::int64_t now_ns, const Window& w) {
    const bool inside = now_ns >= w.start_ns && now_ns < w.end_ns;
    switch (m.kind) {
    case Scanned::Frame:
        if (inside) {
            ++frames;
            if (last_seq != 0 && m.seq > last_seq + 1)
                gaps += m.seq - last_seq - 1;
            latency_ns.push_back(now_ns - m.tick_monotonic_ns);
            frame_bytes.push_back(static_cast<std::uint32_t>(m.bytes));
            read_newest_ns_ = now_ns - m.tick_monotonic_ns;
        }
        last_seq = m.seq;
        break;
    case Scanned::FramesDropped:
        if (inside)
            dropped += m.dropped;
        break;
    case Scanned::Goodbye:
        failed = true;
        error = "Goodbye from the daemon";
        break;
    case Scanned::Bad:
        failed = true;
        error = "malformed message";
        break;
    case Scanned::Other:
        break;
    }
}

void ClientStats::endRead() {
    if (read_newest_ns_ >= 0)
        newest_ns.push_back(read_newest_ns_);
    read_newest_ns_ = -1;
}

namespace {

double percentileUs(const std::vector<std::int64_t>& sorted, double q) {
    if (sorted.empty())
        return 0.0;
    const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
    return static_cast<double>(sorted[std::min(i, sorted.size() - 1)]) / 1000.0;
}

} // namespace

Summary summarise(std::vector<ClientStats>& clients, double window_s) {
    Summary s;
    s.clients = static_cast<int>(clients.size());
    std::vector<std::int64_t> all, newest;
    std::vector<std::uint32_t> sizes;
    double fps_sum = 0.0;
    std::uint64_t bytes = 0;
    s.fps_min = clients.empty() ? 0.0 : 1e18;
    s.first_p50_us = clients.empty() ? 0.0 : 1e18;
    for (auto& c : clients) {
        std::vector<std::int64_t> own = c.latency_ns;
        std::sort(own.begin(), own.end());
        if (!own.empty()) {
            s.first_p50_us = std::min(s.first_p50_us, percentileUs(own, 0.50));
            s.last_p50_us = std::max(s.last_p50_us, percentileUs(own, 0.50));
        }
        all.insert(all.end(), c.latency_ns.begin(), c.latency_ns.end());
        newest.insert(newest.end(), c.newest_ns.begin(), c.newest_ns.end());
        sizes.insert(sizes.end(), c.frame_bytes.begin(), c.frame_bytes.end());
        const double fps = static_cast<double>(c.frames) / window_s;
        fps_sum += fps;
        s.fps_min = std::min(s.fps_min, fps);
        s.frames += c.frames;
        s.gaps += c.gaps;
        s.dropped += c.dropped;
        bytes += c.bytes;
        if (c.failed) {
            ++s.failed;
            if (s.first_error.empty())
                s.first_error = c.error;
        }
    }
    if (s.first_p50_us > 1e17)
        s.first_p50_us = 0.0;
    std::sort(all.begin(), all.end());
    s.bytes_per_frame = s.frames ? static_cast<double>(bytes) / static_cast<double>(s.frames) : 0;
    s.fps_mean = clients.empty() ? 0.0 : fps_sum / static_cast<double>(clients.size());
    s.p50_us = percentileUs(all, 0.50);
    s.p99_us = percentileUs(all, 0.99);
    s.p999_us = percentileUs(all, 0.999);
    s.max_us = all.empty() ? 0.0 : static_cast<double>(all.back()) / 1000.0;
    std::sort(sizes.begin(), sizes.end());
    if (!sizes.empty()) {
        s.frame_bytes_p50 = sizes[sizes.size() / 2];
        s.frame_bytes_max = sizes.back();
    }
    std::sort(newest.begin(), newest.end());
    s.newest_p50_us = percentileUs(newest, 0.50);
    s.newest_p99_us = percentileUs(newest, 0.99);
    s.newest_p999_us = percentileUs(newest, 0.999);
    return s;
}

} // namespace handd::load
