// The server's spdlog logger.
#include "daemon/server/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace handd::server {

spdlog::logger& serverLog() {
    static const std::shared_ptr<spdlog::logger> log = [] {
        if (auto existing = spdlog::get("server"))
            return existing;
        // stderr, like the runtime's loggers: stdout stays free for data.
        try {
            return spdlog::stderr_color_mt("server");
        } catch (const spdlog::spdlog_ex&) {
            return spdlog::get("server"); // registered meanwhile by another thread
        }
    }();
    return *log;
}

} // namespace handd::server
