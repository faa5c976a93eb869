// Liberty / Patriot control on bulk endpoints: binary, cm, output list, station map, stream.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/transport/usb_endpoints.hpp"

namespace handd::drivers::polhemus_usb {

enum class Model { Liberty, Patriot };

// One row of the PID table with the endpoints the facts give it (a model the facts give
// none keeps the HS endpoints as its preference; the descriptor decides, see pickEndpoint).
struct Product {
    std::uint16_t pid = 0;
    const char* name = "";
    std::uint8_t out = 0x02;
    std::uint8_t in = 0x82;
    bool hs = false; // takes @B0 (USB buffering off)
};

inline constexpr std::uint16_t kVendor = 0x0F44;
std::span<const Product> products(Model model);
transport::UsbMatch usbMatch(Model model, std::string serial, std::string port);

struct LinkConfig {
    Model model = Model::Liberty;
    // The stations whose poses are reported (each sample's sensor); each must be detected
    // and active in the station map.
    std::vector<int> stations{1};
    // The hemisphere as H*,x,y,z: the direction the sensor stays on (forward: 1,0,0).
    std::array<int, 3> hemisphere{1, 0, 0};
};

// The driver on any UsbEndpoints: the real factory passes transport::openUsb, tests a
// FakeUsbDevice's opener.
std::unique_ptr<TrackerDriver> makeTrackerOn(std::string spec, const LinkConfig& config,
                                             transport::UsbMatch match, transport::UsbOpener open);

// The output list command handd sends: "O*,8,9,3,7\r" (Liberty) or "O*,2,7\r" (Patriot).
std::string outputList(Model model);

} // namespace handd::drivers::polhemus_usb
