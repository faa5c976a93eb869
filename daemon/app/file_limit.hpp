// The descriptors max_clients needs against RLIMIT_NOFILE, checked (and raised) at start.
#pragma once

#include <cstddef>
#include <string>

namespace handd::app {

// Descriptors the daemon uses besides its clients: devices, listeners, io_uring, recordings,
// eventfds and timers of the io threads, with margin.
inline constexpr std::size_t kBaseDescriptors = 64;

struct FileLimit {
    std::size_t soft = 0, hard = 0;
    bool raised = false; // the soft limit was raised to what max_clients needs
};

// Raises the soft RLIMIT_NOFILE towards the hard one when max_clients, the refused
// connections being told so (server::kMaxRefusing) and kBaseDescriptors need it. Throws
// config::ConfigError naming `origin` (where max_clients came from) when even the hard limit is too
// low: the daemon refuses to start rather than fail at accept().
FileLimit ensureFileLimit(std::size_t max_clients, const std::string& origin);

} // namespace handd::app
