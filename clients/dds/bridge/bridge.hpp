// handd-dds's loop: the daemon's stream through the client library, onto the DDS topics;
// reconnecting with back-off while the daemon is away.
#pragma once

#include <atomic>
#include <cstdint>

#include "clients/dds/bridge/config.hpp"

namespace handd::dds {

struct BridgeCounters {
    std::uint64_t frames = 0;
    std::uint64_t reconnects = 0;
    std::uint64_t frames_dropped = 0; // by the daemon, for this session (FramesDropped)
    std::uint64_t bad_frames = 0;     // frames the bridge could not use (logged)
};

// Runs until `stop` is set; returns the counters. Throws std::runtime_error when DDS cannot
// start (the daemon being away is no error: it waits for it).
BridgeCounters runBridge(const BridgeConfig& config, const std::atomic<bool>& stop);

} // namespace handd::dds
