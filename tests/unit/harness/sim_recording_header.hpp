// The header of an input recording of the built-in simulator at 1 kHz, for recordings made in
// tests.
#pragma once

#include <string>

#include "recording/input/input_format.hpp"

namespace handd::testing {

inline std::string simRecordingHeader() {
    recording::InputRecordingHeader h;
    h.glove_spec = "sim";
    h.glove_layout = "cyberglove22";
    h.channel_count = 22;
    h.tracker_spec = "sim";
    h.tick_rate_hz = 1000.0;
    return recording::encodeHeader(h);
}

} // namespace handd::testing
