// The devices of the [[hand]] tables: each hand's glove by its spec, the trackers shared by device.
#pragma once

#include <vector>

#include "daemon/app/driver_table.hpp"
#include "daemon/app/hand_options.hpp"

namespace handd::app {

struct Options;

// Hand 0's devices in Devices' glove and tracker, the others' in more_hands. Trackers go
// through openTrackers (one device opened once for the hands whose specs name it), gloves are
// each opened from their own spec. Throws config::ConfigError: two hands on one glove, a sim
// glove and tracker of one hand on different sides, a glove that knows its side at opening
// on the other side than its table's, or two devices on one serial port (checkPorts; each
// naming both).
Devices openHands(const std::vector<HandOptions>& hands);

// Any two devices of the hands on one serial port: the same path, two paths of one device (a
// symlink, /dev/serial/by-id/..., another node of the same device number), hand 0's glove and
// hand 1's tracker alike. Throws config::ConfigError naming both specs and their origins, as
// two hands on one glove (checkHands): "FILE: tracker.spec and FILE: glove: \"flock:/dev/ttyUSB0\"
// and \"cyberglove:/dev/ttyUSB0\" name one serial port (/dev/ttyUSB0): a glove and a tracker
// each need a port of their own". The specs of several sensors of one tracker (two birds of
// one Flock: the same kind and path, symlinks resolved) are one device and pass; USB, sim and
// replay specs have no port. A path that does not resolve (a device not plugged in) is
// compared as given.
void checkPorts(const std::vector<HandOptions>& hands);

// The devices of `options` as a start opens them: the single-hand form through openDevices,
// [[hand]] tables through openHands, each after checkPorts. Nothing is opened before a
// driver's start. Throws config::ConfigError. A reload checks its changed specs through this,
// with `read_recording` false (a replay's recording is read at start only).
Devices openConfigured(const Options& options, bool read_recording = true);

} // namespace handd::app
