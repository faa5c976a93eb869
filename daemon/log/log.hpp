// The daemon's loggers, one per category: log::server().warn("client {}: ...", id).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "daemon/log/pipeline.hpp"
#include "daemon/log/record.hpp"

namespace handd::log {

// Every line, whoever logs it, goes through one path: the level threshold, the rate limit
// of its source (the call site: its format string), formatting into a stack buffer,
// escaping of control characters and broken UTF-8 (so client-supplied text cannot forge a
// line), a bounded lock-free queue, and the writer thread that feeds the sink. Callers
// never wait, never allocate for a line that fits 1 kB, and may be the loop thread.
class Logger {
public:
    explicit constexpr Logger(Category category)
        : category_(category) {}

    template <typename... Args> void trace(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Trace, f, std::forward<Args>(args)...);
    }
    template <typename... Args> void debug(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Debug, f, std::forward<Args>(args)...);
    }
    template <typename... Args> void info(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Info, f, std::forward<Args>(args)...);
    }
    template <typename... Args> void warn(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Warn, f, std::forward<Args>(args)...);
    }
    template <typename... Args> void error(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Error, f, std::forward<Args>(args)...);
    }
    template <typename... Args> void critical(fmt::format_string<Args...> f, Args&&... args) {
        log(Level::Critical, f, std::forward<Args>(args)...);
    }

    template <typename... Args>
    void log(Level level, fmt::format_string<Args...> f, Args&&... args) {
        if (!enabled(level))
            return;
        emit(level, fmt::string_view(f), fmt::make_format_args(args...));
    }

    static bool enabled(Level level);

private:
    void emit(Level level, fmt::string_view format, fmt::format_args args) const;
    Category category_;
};

Logger& runtime(); // the loop, controls, replay, recorders
Logger& server();  // acceptors, sessions, authorisation
Logger& config();  // flags, config and scene files, reloads
Logger& drivers(); // devices (and spdlog's default logger, which drivers may use)
Logger& app();     // start, stop, signals, systemd

enum class Target { Auto, Journal, Stderr };
bool targetFromName(std::string_view name, Target& target); // auto | journal | stderr
std::string_view targetName(Target target);                 // targetFromName's name of it

struct Config {
    Target target = Target::Auto; // Auto: the journal when stderr is its stream
    Level level = Level::Info;
    std::shared_ptr<Sink> sink; // set: replaces the target's sink (embedding, tests)
};

// At start, before the threads that log; may be called again (a reload).
void configure(const Config& config);
// Waits until every line logged before is written (the daemon's exit, tests).
void flush();
// Stops the writer after writing everything; later lines are written by their callers.
void shutdown();
PipelineStats stats();

// spdlog's default logger (spdlog::info(...)) feeds this path too, category "drivers"
// unless its logger is named after another category. Done by configure().
void captureSpdlog();

namespace detail {
// A line formatted elsewhere (the spdlog bridge): its source is its text.
void forward(Level level, Category category, std::string_view text);
} // namespace detail

} // namespace handd::log
