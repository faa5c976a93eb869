// Factory of the simulated devices: a glove and a tracker that play a named scenario live.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"
#include "model/calibration.hpp"

namespace handd::sim {

// What a sim spec says: "sim:SCENARIO?glove_hz=H&tracker_hz=H&side=left" (docs/model.md),
// and which of the scenario's hands a device plays. A two-hand scenario is opened once per
// hand from the one spec: hand 0's glove and tracker, then hand 1's (makeScenario(scenario,
// side)->handCount() says how many it has; side(hand) the side each glove reports).
struct SimOptions {
    std::string scenario = "demo";
    double glove_hz = 100.0;
    double tracker_hz = 120.0;
    model::Side side = model::Side::Right; // left: the mirror image (roles swapped for two)
    int hand = 0;                          // in [0, handCount())
};

// Both throw std::invalid_argument when the scenario is unknown or has no such hand. Scenario
// time is shared by every simulated device of the process, so gloves and trackers, of one
// hand or of both, play the same instant.
std::unique_ptr<drivers::GloveDriver>
makeGlove(const SimOptions& options, model::GloveLayout layout = model::GloveLayout::CyberGlove22);
std::unique_ptr<drivers::TrackerDriver> makeTracker(const SimOptions& options);
std::unique_ptr<drivers::GloveDriver>
makeGlove(std::string_view scenario, model::GloveLayout layout = model::GloveLayout::CyberGlove22,
          double rate_hz = 100.0);
std::unique_ptr<drivers::TrackerDriver> makeTracker(std::string_view scenario,
                                                    double rate_hz = 120.0);

// CLOCK_MONOTONIC time (ns) of scenario time 0, fixed by the first call or device start.
std::int64_t scenarioOriginNs();

} // namespace handd::sim
