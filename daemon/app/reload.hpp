// SIGHUP: the options read again; what may change at run time becomes controls, the rest waits.
#pragma once

#include <string>
#include <vector>

#include "daemon/app/options.hpp"
#include "daemon/app/server_files.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::app {

// At run time the scene (its file read again) and the [model] parameters change through
// the ordinary controls, so a recording holds them and a replay matches. The log level
// changes at once. Listen endpoints, devices, rate, hand, calibration, priority, recording,
// the [server] table and the log target are bound at start: a change is reported as
// needing a restart and not applied. The [server] files named as at start are read again:
// a token or TLS file rewritten in place is applied (server_files.hpp).
struct ReloadPlan {
    std::vector<v1::Control> controls;     // changed parameters first, then the scene
    std::vector<std::string> applied;      // "kr 1 -> 0.25", "scene FILE (3 objects)"
    std::vector<std::string> restart_only; // "rate 1000 -> 500"
    ServerFilesChange server_files;        // tokens, TLS context (also named in `applied`)
};

// Throws config::ConfigError when the scene file is bad, a token or TLS file is one a start
// would refuse (planServerFiles), or when a changed device spec is one a start would refuse (a
// spec's own error, two devices on one port: openConfigured's message): then nothing is applied.
ReloadPlan planReload(const Options& running, const Options& fresh);

// What runs after the plan is applied: `fresh`, except what needs a restart, from `running`.
Options afterReload(const Options& running, const Options& fresh);

} // namespace handd::app
