// The devices of the [[hand]] tables: each hand's glove by its spec, the trackers shared by device.
#pragma once

#include <vector>

#include "daemon/app/driver_table.hpp"
#include "daemon/app/hand_options.hpp"

namespace handd::app {

// Hand 0's devices in Devices' glove and tracker, the others' in more_hands. Trackers go
// through openTrackers (one device opened once for the hands whose specs name it), gloves are
// each opened from their own spec. Throws config::ConfigError: two hands on one glove, a sim
// glove and tracker of one hand on different sides, or a glove that knows its side at opening
// on the other side than its table's (naming both).
Devices openHands(const std::vector<HandOptions>& hands);

} // namespace handd::app
