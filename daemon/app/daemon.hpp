// handd as a whole: options -> devices, runtime and server, run until a signal or the end.
#pragma once

#include <string>

namespace handd::app {

// The daemon's main: parses flags and config, runs, returns the exit status (0, 1 runtime
// failure, 2 usage or config error).
int main(int argc, char** argv);

// The io threads' SCHED_FIFO priority: `io_priority`, lowered to below the loop's, and 0
// (normal scheduling) when the loop's is 0. Lowered, it is a warning naming `io_origin`
// ("FILE: server.io_realtime_priority") when the operator set it, an info line when it is
// the default (`io_origin` empty).
int ioPriorityBelowLoop(int io_priority, int loop_priority, const std::string& io_origin = {});

} // namespace handd::app
