// The Flock of Birds serial driver's factory: "flock:PATH?baud=115200&birds=1&bird=1&...".
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/common/spec.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::drivers::flock {

// Throws SpecError naming the spec and the key when the spec is not acceptable.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec);
// The flock the spec names, reporting every receiver in `birds` (each 1..birds) instead of
// the spec's bird: one serial port, one start-up, group mode's records routed by address.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> birds);
// The device ("flock:" and the port's resolved path), its settings and the spec's bird,
// for openSharedTrackers(). Throws SpecError as makeTracker does.
SensorClaim claimSensor(std::string_view spec);

std::span<const SpecKey> specKeys();

} // namespace handd::drivers::flock
