// CyberGlove device control: the start-up sequence, stream or poll requests, the stop.
#pragma once

#include <chrono>
#include <memory>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/cyberglove/cyberglove_decoder.hpp"

namespace handd::drivers::cyberglove {

struct LinkConfig {
    int channels = 22;
    bool poll = false; // 'G' per reading instead of the 'S' stream
    bool timestamp = false;
    bool status = false;
    int rate_hz = 100; // stream: the glove's sample period is set to 1/rate
};

// The period words of "t w1 w2": w1 * w2 / 115200 s.
struct PeriodWords {
    int w1 = 1152;
    int w2 = 1;
};
PeriodWords periodWords(int rate_hz);

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, GloveEmitter& emitter);

} // namespace handd::drivers::cyberglove
