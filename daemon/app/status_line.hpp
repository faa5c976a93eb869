// The one-line status the daemon prints every second (--status, `make run`).
#pragma once

#include <cstdint>
#include <string>

#include "daemon/runtime/loop_snapshot.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::app {

struct ServerCounts {
    std::size_t clients = 0;
    std::uint64_t frames_dropped = 0;
    std::uint64_t written_frames = 0; // ServerStats::written_*: 0, none in the last seconds
    std::int64_t written_p99_ns = 0, written_max_ns = 0;
};

// e.g. "tick 1000.0 Hz p99 42us missed 0 | clients 1 drops 0 rec-drops 0 | written p99 80us
// max 310us | FREE 12 CORR 1 CONT 2 | obj 1 at (0.010, 0.000, 0.050) | grasp FREE_HAND |
// reload-fails 0"
std::string statusLine(const runtime::LoopSnapshot& s, const ServerCounts& server,
                       std::uint64_t reload_failures = 0);

// The recorders' part, in the status line and in STATUS=: "rec-drops 0" without a recorder,
// else with each file's state, "rec-drops 1234 (input failed: ENOSPC, frames recording)".
std::string recordingText(const runtime::LoopSnapshot& s);

// The devices' part, put before it: e.g. "glove streaming 100 Hz 0 resyncs | tracker LOST
// (1 reconnects) | " (docs/drivers.md, "For the daemon"); with two hands each device after
// its hand, "hand 0 glove streaming ... | hand 0 tracker ... | hand 1 glove ...".
std::string deviceLine(const v1::Status& status);

} // namespace handd::app
