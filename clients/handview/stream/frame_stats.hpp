// Rates, conflation, latency and device states from the frames and events a source sees.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clients/handview/scene/overlay.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::view {

class FrameStats {
public:
    void reset(); // a new connection
    // `received_ns` on the client clock; `offset_ns` maps it to the daemon's.
    void onFrame(const v1::Frame& frame, std::int64_t received_ns, std::uint32_t decimation,
                 std::optional<std::int64_t> offset_ns);
    void onEvent(const v1::Event& event);

    double tickHz() const;  // ticks per second of the daemon, over the last second
    double frameHz() const; // frames received per second, over the last second
    std::optional<double> latencyReceiveMs() const { return latency_ms_; }
    std::uint64_t dropped() const { return dropped_; }
    std::uint64_t conflated() const { return conflated_; }
    // Glove and tracker: events where the daemon sent them, else the frame's sample ages.
    std::vector<DeviceLine> devices() const;

private:
    struct Seen {
        std::uint64_t seq;
        std::int64_t tick_ns, received_ns;
    };
    std::deque<Seen> window_;
    std::optional<std::uint64_t> last_seq_;
    std::optional<double> latency_ms_;
    // The offset latency_ms_ was reckoned with: a better one (a round trip less delayed)
    // restarts it, so that the first pings' error does not linger in the average.
    std::optional<std::int64_t> latency_offset_ns_;
    std::uint64_t dropped_ = 0, conflated_ = 0;
    struct Device {
        bool from_event = false, connected = false;
        std::string spec, message;
        bool valid = false;
        std::int64_t age_ns = 0;
    };
    std::map<int, Device> devices_; // by DeviceRole
};

} // namespace handd::view
