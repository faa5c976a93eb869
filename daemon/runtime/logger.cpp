// The runtime's named spdlog loggers (one per category), created on first use.
#include "daemon/runtime/logger.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace handd::runtime::log {
namespace {

std::shared_ptr<spdlog::logger> named(const std::string& name) {
    if (auto logger = spdlog::get(name))
        return logger;
    // stderr: stdout stays free for tools that print data.
    try {
        return spdlog::stderr_color_mt(name);
    } catch (const spdlog::spdlog_ex&) {
        return spdlog::get(name); // another thread registered it first
    }
}

} // namespace

std::shared_ptr<spdlog::logger> runtime() {
    static const auto logger = named("runtime");
    return logger;
}

std::shared_ptr<spdlog::logger> config() {
    static const auto logger = named("config");
    return logger;
}

} // namespace handd::runtime::log
