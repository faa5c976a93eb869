// Flock of Birds device control: reset, FBB auto-configuration, group mode, formats, stream.
#pragma once

#include <memory>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/flock/flock_protocol.hpp"

namespace handd::drivers::flock {

struct LinkConfig {
    int birds = 1; // on the FBB; 1 is a standalone bird
    int bird = 1;  // whose pose is reported
    Hemisphere hemisphere = kHemispheres[0];
    bool ert = false; // extended-range transmitter: 144 in full scale
    Format format = Format::PositionQuaternion;
    bool rts_reset = true; // where the port has an RTS line
};

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, TrackerEmitter& emitter);

} // namespace handd::drivers::flock
