// The client clock every handview time stamp uses (CLOCK_MONOTONIC, as the Ping's).
#include <chrono>

#include "clients/handview/stream/frame_source.hpp"

namespace handd::view {

std::int64_t monotonicNowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

} // namespace handd::view
