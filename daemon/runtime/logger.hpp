// The runtime's named spdlog loggers (one per category), created on first use.
#pragma once

#include <memory>

#include <spdlog/spdlog.h>

namespace handd::runtime::log {

std::shared_ptr<spdlog::logger> runtime(); // "runtime": loop, controls, replay
std::shared_ptr<spdlog::logger> config();  // "config": flags, config and scene files

} // namespace handd::runtime::log
