// The Polhemus Fastrak serial driver's factory: "fastrak:PATH?baud=9600&station=1".
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/common/spec.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::drivers::fastrak {

// Throws SpecError naming the spec and the key when the spec is not acceptable.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec);
// The Fastrak the spec names, reporting every station in `stations` (each 1..4) instead of
// the spec's station: one port, one stream of all stations' records.
std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> stations);
// The device ("fastrak:" and the port's resolved path), its settings and the spec's
// station, for openSharedTrackers(). Throws SpecError as makeTracker does.
SensorClaim claimSensor(std::string_view spec);

std::span<const SpecKey> specKeys();

} // namespace handd::drivers::fastrak
