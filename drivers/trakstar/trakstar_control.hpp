// trakSTAR control over bulk endpoints: auto-configure, scaling, format and hemisphere, polled B.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/ascension/ascension_words.hpp"
#include "drivers/trakstar/trakstar_decoder.hpp"
#include "drivers/transport/usb_endpoints.hpp"

namespace handd::drivers::trakstar {

inline constexpr std::uint8_t kOutEndpoint = 0x02;
inline constexpr std::uint8_t kInEndpoint = 0x86;

// VID 0x21E2 (older units 0x04B4) x PIDs 0x1005 trakSTAR, 0x1003 medSAFE, 0x1008 driveBAY2.
const std::vector<transport::UsbProduct>& productTable();
transport::UsbMatch usbMatch(std::string serial, std::string port);

struct LinkConfig {
    // The sensor ports whose poses are reported, each addressed 0xF0 + sensor and polled in
    // turn; each sample's sensor is the one its B asked.
    std::vector<int> sensors{1};
    Format format = Format::PositionAngles;
    ascension::Hemisphere hemisphere = ascension::kHemispheres[0];
    // The least time between two B requests: the tracker measures at about 80 Hz, faster
    // polls return the same measurement again.
    std::chrono::milliseconds poll_interval{5};
};

// The driver on any UsbEndpoints: the real factory passes transport::openUsb, tests a
// FakeUsbDevice's opener.
std::unique_ptr<TrackerDriver> makeTrackerOn(std::string spec, const LinkConfig& config,
                                             transport::UsbMatch match, transport::UsbOpener open);

} // namespace handd::drivers::trakstar
