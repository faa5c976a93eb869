// The server's spdlog logger.
#include "daemon/server/log.hpp"

namespace handd::server {

spdlog::logger& serverLog() {
    static const std::shared_ptr<spdlog::logger> log = [] {
        if (auto existing = spdlog::get("server"))
            return existing;
        auto made = spdlog::default_logger()->clone("server");
        try {
            spdlog::register_logger(made);
        } catch (const spdlog::spdlog_ex&) {
            // Registered meanwhile by another thread: use that one.
            if (auto existing = spdlog::get("server"))
                return existing;
        }
        return made;
    }();
    return *log;
}

} // namespace handd::server
