// The server's logger: handd_log's "server" category (daemon/log/log.hpp).
#pragma once

#include "daemon/log/log.hpp"

namespace handd::server {

// Kept for the session files' call sites; new code calls log::server() directly.
inline log::Logger& serverLog() {
    return log::server();
}

} // namespace handd::server
