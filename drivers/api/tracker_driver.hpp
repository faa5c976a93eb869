// The tracker driver interface: a device that produces timestamped 6-DoF poses.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>

#include "drivers/api/device_health.hpp"

namespace handd::drivers {

// Pose of the tracker's sensor in the tracker's world frame (for a magnetic tracker: the
// receiver in the transmitter's frame).
struct TrackerSample {
    std::uint64_t seq = 0; // 1, 2, ... per device; 0 means "no sample yet"
    // Host CLOCK_MONOTONIC (ns) at the read that completed this record (for simulated and
    // replayed trackers: the instant the pose stands for). One clock for every device.
    std::int64_t device_time_ns = 0;
    std::array<double, 3> position{};                      // m
    std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0}; // unit quaternion w, x, y, z
    // The tracker's own time stamp where its protocol carries one, as a raw counter in the
    // device's units (see docs/drivers.md); only differences are meaningful.
    std::optional<std::uint64_t> device_stamp;
    // The device's sensor that measured it, as its spec names it (a Flock's bird, a
    // Fastrak's or Liberty's station, a trakSTAR's sensor port): a device with several
    // sensors reports them all through one link (drivers/common/tracker_sharing.hpp routes
    // them); 0 for trackers with one pose and no sensor number (sim, replay).
    int sensor = 0;
};
static_assert(std::is_trivially_copyable_v<TrackerSample>, "samples go through latest-value slots");

// Called on the driver's own thread; must not block.
using TrackerSink = std::function<void(const TrackerSample&)>;

class TrackerDriver {
public:
    virtual ~TrackerDriver() = default;
    virtual std::string spec() const = 0;
    virtual void start(TrackerSink sink) = 0;
    virtual void stop() = 0; // joins the thread; idempotent

    // State, counters and last error of the device link; any thread. Devices without a
    // link keep the default (streaming, nothing counted).
    virtual const DeviceHealth& health() const { return linklessHealth(); }
    // Receives state changes and errors on the device thread; set before start(). Devices
    // without a link have none to report and ignore it.
    virtual void setListener(DeviceListener /*listener*/) {}
};

} // namespace handd::drivers
