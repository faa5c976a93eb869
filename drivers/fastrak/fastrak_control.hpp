// Fastrak device control: stop, status check, units, output lists, format, continuous mode.
#pragma once

#include <memory>
#include <vector>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"

namespace handd::drivers::fastrak {

struct LinkConfig {
    // The stations whose poses are reported (each sample's sensor), each 1..4.
    std::vector<int> stations{1};
    bool binary = true;
};

// The output list every station gets: position, quaternion, then a space (binary, 32-byte
// records) or CR/LF (ASCII, 54-byte records).
std::vector<int> outputItems(bool binary);

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, TrackerEmitter& emitter);

} // namespace handd::drivers::fastrak
