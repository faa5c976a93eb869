// Polhemus Liberty and Patriot USB factories: "liberty-usb?station=1", "patriot-usb?station=1".
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "drivers/api/tracker_driver.hpp"
#include "drivers/common/spec.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::drivers::polhemus_usb {

// Throw SpecError naming the spec and the key when the spec is not acceptable.
std::unique_ptr<TrackerDriver> makeLibertyTracker(std::string_view spec);
std::unique_ptr<TrackerDriver> makePatriotTracker(std::string_view spec);
// The tracker the spec names, reporting every station in `stations` instead of the spec's
// station: one USB device, one continuous stream of all stations' records.
std::unique_ptr<TrackerDriver> makeLibertyTracker(std::string_view spec,
                                                  std::span<const int> stations);
std::unique_ptr<TrackerDriver> makePatriotTracker(std::string_view spec,
                                                  std::span<const int> stations);
// The device ("liberty-usb?serial=S&port=P": the USB device as the spec finds it), its
// settings and the spec's station, for openSharedTrackers(). Throw SpecError as the
// factories do.
SensorClaim claimLibertySensor(std::string_view spec);
SensorClaim claimPatriotSensor(std::string_view spec);

std::span<const SpecKey> libertySpecKeys();
std::span<const SpecKey> patriotSpecKeys();

} // namespace handd::drivers::polhemus_usb
