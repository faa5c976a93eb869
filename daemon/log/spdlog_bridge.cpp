// spdlog's default logger as a front of handd_log, for code that logs with spdlog (drivers).
#include <mutex>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "daemon/log/log.hpp"

namespace handd::log {
namespace {

Level fromSpdlog(spdlog::level::level_enum level) {
    switch (level) {
    case spdlog::level::trace:
        return Level::Trace;
    case spdlog::level::debug:
        return Level::Debug;
    case spdlog::level::info:
        return Level::Info;
    case spdlog::level::warn:
        return Level::Warn;
    case spdlog::level::err:
        return Level::Error;
    case spdlog::level::critical:
        return Level::Critical;
    default:
        return Level::Off;
    }
}

Category categoryOf(std::string_view logger_name) {
    for (std::size_t i = 0; i < kCategoryCount; ++i)
        if (categoryName(static_cast<Category>(i)) == logger_name)
            return static_cast<Category>(i);
    return Category::Drivers;
}

// No lock of spdlog's own: forward() is safe from any thread.
class BridgeSink final : public spdlog::sinks::base_sink<spdlog::details::null_mutex> {
protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {
        detail::forward(fromSpdlog(msg.level),
                        categoryOf({msg.logger_name.data(), msg.logger_name.size()}),
                        std::string_view(msg.payload.data(), msg.payload.size()));
    }
    void flush_() override {}
};

} // namespace

void captureSpdlog() {
    static std::once_flag once;
    std::call_once(once, [] {
        auto logger = std::make_shared<spdlog::logger>("drivers", std::make_shared<BridgeSink>());
        logger->set_level(spdlog::level::trace); // the threshold is handd_log's
        spdlog::set_default_logger(std::move(logger));
    });
}

} // namespace handd::log
