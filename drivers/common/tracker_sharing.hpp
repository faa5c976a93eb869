// One tracker device opened once for several specs, each sensor routed to its own spec.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/common/spec.hpp"

namespace handd::drivers {

// What one spec asks of a device that has several sensors: which device, with which
// device-level settings, and which of its sensors.
struct SensorClaim {
    std::string spec;   // as given
    std::string device; // the device it names: "flock:/dev/ttyUSB0", "liberty-usb?serial=S&port="
    // Every other key's value (given or its default): the settings of the whole device.
    std::map<std::string, std::string, std::less<>> options;
    std::string selector; // the key that picks the sensor: "bird", "station", "sensor"
    int sensor = 1;
};

// From a checked spec: `device` names the device; every key but the selector and the
// address keys (those already in `device`) is a device option.
SensorClaim claimOf(const ParsedSpec& parsed, std::string device, std::string_view selector,
                    std::initializer_list<std::string_view> address_keys = {});

// A serial port's path as one device has one name: symlinks (/dev/serial/by-id/...)
// resolved; the path as given when it does not resolve (the open then says why).
std::string devicePath(const std::string& path);

// Opens one driver for the device that `spec` names, reporting every sensor in `sensors`
// (each sample's `sensor` says whose); throws SpecError like the driver's factory.
using OpenSensors =
    std::function<std::unique_ptr<TrackerDriver>(const std::string& spec, std::span<const int>)>;

struct SensorRequest {
    SensorClaim claim;
    OpenSensors open;
};

// Two specs that name one device inconsistently: different device settings, or the same
// sensor twice. what() names both specs; first and second are their request indices.
class SharingError : public std::invalid_argument {
public:
    SharingError(std::size_t first, std::size_t second, const std::string& message)
        : std::invalid_argument(message)
        , first_(first)
        , second_(second) {}
    std::size_t first() const { return first_; }
    std::size_t second() const { return second_; }

private:
    std::size_t first_;
    std::size_t second_;
};

// One tracker per request, in the requests' order. Requests that name one device (the same
// `device`) share one driver, opened for the union of their sensors: each handle's sink
// gets its own sensor's samples only, numbered 1, 2, ... per handle; its health is the
// shared link's. The device starts with the first handle started and stops with the last
// stopped (or destroyed). A request alone on its device gets its own driver, unwrapped, as
// its factory makes it. Throws SharingError before anything is opened.
std::vector<std::unique_ptr<TrackerDriver>> openSharedTrackers(std::vector<SensorRequest> requests);

} // namespace handd::drivers
