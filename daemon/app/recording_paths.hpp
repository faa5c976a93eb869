// The recorders' files against each other and against the recording being replayed.
#pragma once

#include "daemon/app/options.hpp"

namespace handd::app {

// Throws config::ConfigError when --record-input and --record-frames name one file, or
// --record-frames the recording a replay reads: each recorder would write over the other's
// records (or the replayed file) while both reported it written. One file is the same path
// with symlinks resolved, or the same inode where both exist.
void checkRecordingPaths(const Options& options);

} // namespace handd::app
