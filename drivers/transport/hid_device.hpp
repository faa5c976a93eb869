// HID devices found by vendor/product ids (and serial number), read a report at a time.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "drivers/transport/usb_endpoints.hpp"

namespace handd::drivers::transport {

// The first plugged-in device whose ids are in the table (in table order), with this
// serial number when one is given.
struct HidMatch {
    std::string what; // "5DT Data Glove Ultra"
    std::vector<UsbProduct> products;
    std::string serial;
};

// An opened HID device. Reads throw std::system_error (no_such_device) once it is unplugged
// (hidapi's read returns -1). Not thread-safe: one device thread uses it.
class HidDevice {
public:
    virtual ~HidDevice() = default;
    virtual const UsbProduct& product() const = 0;
    virtual std::string location() const = 0; // "/dev/hidraw3, serial 1234"
    // One input report (without a report id byte when the device numbers none); 0 on timeout.
    virtual std::size_t readReport(std::span<std::uint8_t> buffer,
                                   std::chrono::milliseconds timeout) = 0;
    // One output report; the first byte is the report id (0 when the device numbers none).
    virtual void writeReport(std::span<const std::uint8_t> report) = 0;
    virtual void close() = 0; // idempotent; the destructor closes too
};

using HidOpener = std::function<std::unique_ptr<HidDevice>(const HidMatch&)>;
// The product id of the device openHid would open, without opening it; nullopt when none
// is plugged in.
using HidProbe = std::function<std::optional<std::uint16_t>(const HidMatch&)>;

// The real device through hidapi (hidraw). Throws std::system_error: no_such_device with
// "no <what> (VID ..., PID ...) found; is it plugged in, and may this user open
// /dev/hidraw*? see systemd/70-handd.rules", permission_denied when it is there but cannot
// be opened.
std::unique_ptr<HidDevice> openHid(const HidMatch& match);
std::optional<std::uint16_t> probeHid(const HidMatch& match);

} // namespace handd::drivers::transport
