// The trakSTAR / medSAFE / driveBAY USB driver's factory: "trakstar-usb?sensor=1".
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/common/spec.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::drivers::trakstar {

// Throws SpecError naming the spec and the key when the spec is not acceptable.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec);
// The tracker the spec names, polling every port in `sensors` (each 1..4) in turn instead of
// the spec's sensor.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> sensors);
// The device ("trakstar-usb?serial=S&port=P"), its settings and the spec's sensor, for
// openSharedTrackers(). Throws SpecError as makeTracker does.
SensorClaim claimSensor(std::string_view spec);

std::span<const SpecKey> specKeys();

} // namespace handd::drivers::trakstar
