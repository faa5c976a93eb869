// The tracker driver interface: a device that produces timestamped 6-DoF poses.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace handd::drivers {

// Pose of the tracker's sensor in the tracker's world frame.
struct TrackerSample {
    std::uint64_t seq = 0;            // 1, 2, ... per device; 0 means "no sample yet"
    std::int64_t device_time_ns = 0;  // CLOCK_MONOTONIC when the pose was measured
    std::array<double, 3> position{}; // m
    std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0}; // unit quaternion w, x, y, z
};

// Called on the driver's own thread; must not block.
using TrackerSink = std::function<void(const TrackerSample&)>;

class TrackerDriver {
public:
    virtual ~TrackerDriver() = default;
    virtual std::string spec() const = 0;
    virtual void start(TrackerSink sink) = 0;
    virtual void stop() = 0; // joins the thread; idempotent
};

} // namespace handd::drivers
