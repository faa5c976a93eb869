// The server's spdlog logger ("server"), sharing the default logger's sinks.
#pragma once

#include <memory>

#include <spdlog/spdlog.h>

namespace handd::server {

spdlog::logger& serverLog();

} // namespace handd::server
