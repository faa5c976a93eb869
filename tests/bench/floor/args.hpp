// handd_floor's command line: the part of handd's that handd_load passes, plus its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace handd::floor {

struct Args {
    std::uint16_t tcp_port = 0; // on 127.0.0.1
    std::string unix_path;      // empty: no Unix socket
    double rate_hz = 1000;
    double duration_s = 30;
    int fifo_priority = 20; // SCHED_FIFO of the one thread, as handd's loop; 0: normal
    // Each frame as written, framing included: handd's with all contents.
    std::size_t frame_bytes = 6332;
};

// Throws std::invalid_argument with the reason. handd's --glove, --tracker, --config take a
// value and are ignored, as is --status (the status line is always printed).
Args parseArgs(int argc, char** argv);

extern const char* const kUsage;

} // namespace handd::floor
