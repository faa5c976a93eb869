// Flock of Birds device control: reset, FBB auto-configuration, group mode, formats, stream.
#pragma once

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/flock/flock_protocol.hpp"

namespace handd::drivers::flock {

struct LinkConfig {
    int birds = 1; // receivers; with no ERC, 1 is a standalone bird
    // The receivers whose poses are reported, each 1..birds; each sample's sensor is its
    // receiver (the spec's bird), whatever its FBB address.
    std::vector<int> reported{1};
    bool ert = false; // an extended-range controller is FBB unit 1; 144 in full scale
    Hemisphere hemisphere = kHemispheres[0];
    Format format = Format::PositionQuaternion;
    bool rts_reset = true; // where the port has an RTS line
    // The pause before and after P 50 (the manual asks for at least 300 ms each side).
    std::chrono::milliseconds autoconfig_wait{600};

    // FBB units: the receivers, and the ERC before them.
    int units() const { return birds + (ert ? 1 : 0); }
    // More than one unit: the host addresses each, the flock runs in group mode.
    bool fbb() const { return units() > 1; }
    // The FBB address of receiver r (1..birds): past the ERC when there is one.
    int address(int receiver) const { return receiver + (ert ? 1 : 0); }
    bool reports(int receiver) const {
        return std::find(reported.begin(), reported.end(), receiver) != reported.end();
    }
};

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, TrackerEmitter& emitter);

} // namespace handd::drivers::flock
