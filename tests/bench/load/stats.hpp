// Per-client measurements of one run, and the percentiles and rates merged from them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tests/bench/load/wire.hpp"

namespace handd::load {

// Measurement window, CLOCK_MONOTONIC ns: frames received before `start` are warm-up.
struct Window {
    std::int64_t start_ns = 0;
    std::int64_t end_ns = 0;
};

struct ClientStats {
    std::uint64_t frames = 0;   // received inside the window
    std::uint64_t gaps = 0;     // seq numbers skipped inside the window
    std::uint64_t dropped = 0;  // FramesDropped.count reported by the daemon inside the window
    std::uint64_t bytes = 0;    // read inside the window, all messages
    std::uint64_t last_seq = 0; // 0: no frame yet
    bool failed = false;        // connect error, Goodbye, bad message, EOF
    std::string error;
    std::vector<std::int64_t> latency_ns; // one per frame inside the window
    // One per read() that completed frames inside the window: the newest one's age, the
    // frame a client that conflates (clients/lib, handview) draws; the others it skips.
    std::vector<std::int64_t> newest_ns;
    std::vector<std::uint32_t> frame_bytes; // one per frame inside the window (epoll clients)

    // Accounts one message received at `now_ns`.
    void record(const Scanned& m, std::int64_t now_ns, const Window& w);
    // After the messages one read() completed: notes the newest frame's age.
    void endRead();

private:
    std::int64_t read_newest_ns_ = -1;
};

struct Summary {
    int clients = 0, failed = 0;
    double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
    // The same of the newest frame of each read (ClientStats::newest_ns).
    double newest_p50_us = 0, newest_p99_us = 0, newest_p999_us = 0;
    // The median latency of the client served first and of the one served last: what the
    // first write of a tick costs, and what each further client adds.
    double first_p50_us = 0, last_p50_us = 0;
    double fps_min = 0, fps_mean = 0; // frames per client per second
    std::uint64_t frames = 0, gaps = 0, dropped = 0;
    double bytes_per_frame = 0;
    // Frame messages' sizes (ClientStats::frame_bytes; 0 when none were kept).
    std::uint32_t frame_bytes_p50 = 0, frame_bytes_max = 0;
    std::string first_error;
};

Summary summarise(std::vector<ClientStats>& clients, double window_s);

std::int64_t monotonicNs();
// user+system CPU of this process (every thread), seconds.
double processCpuSeconds();

} // namespace handd::load
