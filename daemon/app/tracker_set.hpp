// The trackers of several hands: specs that name one multi-sensor device share one driver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/api/tracker_driver.hpp"

namespace handd::app {

struct TrackerSpec {
    std::string spec;   // "flock:/dev/ttyUSB0?birds=2&bird=1"
    std::string origin; // where it was given, for errors: "--tracker", "FILE: hand 2: tracker"
};

// One tracker per spec, in the specs' order. Specs of a device with several sensors
// (flock, fastrak, liberty-usb, patriot-usb, trakstar-usb) that name the same device (the same kind
// and port, or the same USB serial and port keys) share one driver opened once for all their
// sensors: each tracker gets its own sensor's samples (drivers::openSharedTrackers). Any
// other spec opens alone, as openTracker does. Throws config::ConfigError naming the
// origin and the spec: a spec's own error, or two specs that name one device with
// different settings or the same sensor (naming both).
std::vector<std::unique_ptr<drivers::TrackerDriver>>
openTrackers(const std::vector<TrackerSpec>& specs);

// Whether a spec's kind is one of those whose device carries several sensors (above): two
// such specs of one kind on one port share the device.
bool multiSensorKind(const std::string& spec);

} // namespace handd::app
