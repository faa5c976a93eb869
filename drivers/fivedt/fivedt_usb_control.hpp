// 5DT Data Glove Ultra control over HID: the PID checked against the layout, then reports.
#pragma once

#include <memory>
#include <string>

#include "drivers/common/device_link.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/transport/hid_device.hpp"

namespace handd::drivers::fivedt {

// Every Ultra PID (0x0000..0x0017 of VID 0x5D70), for hidapi and the udev rules.
const transport::HidMatch& ultraIds();

// The driver on any HID transport: the real factory passes openHid / probeHid, tests a
// FakeHidDevice's. sensors_key is the spec's "sensors" value (auto, 5 or 14).
std::unique_ptr<GloveDriver> makeUltraGlove(std::string spec, const std::string& sensors_key,
                                            std::string serial, transport::HidOpener open,
                                            const transport::HidProbe& probe);

} // namespace handd::drivers::fivedt
