// Where handview's frames come from (the daemon or a recording): the newest one and the
// figures the overlay shows, both readable from the render thread without blocking.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clients/handview/scene/overlay.hpp"
#include "clients/handview/stream/subscription.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::view {

struct Snapshot {
    std::shared_ptr<const v1::Welcome> welcome;
    v1::Frame frame;
    std::int64_t received_ns = 0; // client monotonic clock (steady_clock)
    std::uint64_t first_seq = 0;  // of this connection, or of this pass through a recording
    std::uint64_t number = 0;     // frames received so far by this source
};

struct SourceStatus {
    std::string source;
    std::string connection;
    bool connected = false;
    bool live = true;
    std::uint64_t reconnects = 0;
    double nominal_tick_hz = 0.0;
    std::uint32_t decimation = 1;
    double tick_hz = 0.0;
    double frame_hz = 0.0;
    std::optional<std::int64_t> clock_offset_ns; // daemon minus client monotonic clock
    std::optional<std::int64_t> clock_rtt_ns;
    std::optional<double> latency_receive_ms; // smoothed, tick -> received
    std::uint64_t frames_dropped = 0;
    std::uint64_t frames_conflated = 0;
    std::vector<DeviceLine> devices;
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // The newest frame, or null before the first.
    virtual std::shared_ptr<const Snapshot> latest() const = 0;
    virtual SourceStatus status() const = 0;
    // What the renderer draws changed (joint style, ghost): a live source resubscribes.
    virtual void setWants(const DisplayWants& wants) { (void)wants; }
    virtual void togglePause() {}
};

std::int64_t monotonicNowNs();

} // namespace handd::view

namespace handd::view {

// The overlay's words for a source's figures and the frame drawn; `draw_ns` is when it is
// drawn (client clock), for the tick -> draw latency.
StatusInfo statusInfo(const SourceStatus& status, const Snapshot* drawn, std::int64_t draw_ns);

} // namespace handd::view
