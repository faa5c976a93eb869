// 5DT serial control: the Glove 5's init, info and stream commands; the Glove 16 streams unasked.
#pragma once

#include <memory>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"

namespace handd::drivers::fivedt {

enum class SerialModel { Glove5, Glove16 };

struct SerialLinkConfig {
    SerialModel model = SerialModel::Glove5;
    bool wireless = false; // Data Glove 5 at 9600 baud: stream only, no commands
};

// The Data Glove 16's 16 words mapped to the model's 14 channels (layout "5dt14"): words
// 0..13 in the 14-sensor order; 14 (thumb-palm) and 15 (wrist bend) are dropped.
inline constexpr int kDg16Channels = 14;

std::unique_ptr<DeviceLink> makeSerialLink(const SerialLinkConfig& config, GloveEmitter& emitter);

} // namespace handd::drivers::fivedt
