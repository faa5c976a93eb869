// The daemon's loggers, one per category, on one process-wide pipeline.
#include "daemon/log/log.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <mutex>
#include <utility>

namespace handd::log {
namespace {

std::atomic<int> g_threshold{static_cast<int>(Level::Info)};

Pipeline& pipeline() {
    // Never destroyed: a line logged from a static destructor still finds it. shutdown()
    // stops its writer at the daemon's exit.
    static Pipeline* const p = new Pipeline(std::make_shared<StderrSink>());
    return *p;
}

// The source of a line: its format string's address (one per call site) and category.
std::uint64_t sourceKey(const char* format, Category category) {
    const auto key = static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(format)) ^
                     (static_cast<std::uint64_t>(category) << 56);
    return key == 0 ? 1 : key;
}

} // namespace

std::string_view categoryName(Category category) {
    static constexpr std::array<std::string_view, kCategoryCount> names{"runtime", "server",
                                                                        "config", "drivers", "app"};
    return names[static_cast<std::size_t>(category)];
}

std::string_view levelName(Level level) {
    static constexpr std::array<std::string_view, 7> names{"trace", "debug",    "info", "warn",
                                                           "error", "critical", "off"};
    return names[static_cast<std::size_t>(level)];
}

bool levelFromName(std::string_view name, Level& level) {
    for (int i = 0; i <= static_cast<int>(Level::Off); ++i)
        if (levelName(static_cast<Level>(i)) == name) {
            level = static_cast<Level>(i);
            return true;
        }
    return false;
}

int syslogPriority(Level level) {
    switch (level) {
    case Level::Trace:
    case Level::Debug:
        return 7; // LOG_DEBUG
    case Level::Info:
        return 6; // LOG_INFO
    case Level::Warn:
        return 4; // LOG_WARNING
    case Level::Error:
        return 3; // LOG_ERR
    case Level::Critical:
    case Level::Off:
        return 2; // LOG_CRIT
    }
    return 6;
}

// The config's names of the targets, both ways.
constexpr std::pair<std::string_view, Target> kTargetNames[] = {
    {"auto", Target::Auto}, {"journal", Target::Journal}, {"stderr", Target::Stderr}};

bool targetFromName(std::string_view name, Target& target) {
    for (const auto& [text, t] : kTargetNames)
        if (name == text) {
            target = t;
            return true;
        }
    return false;
}

std::string_view targetName(Target target) {
    for (const auto& [text, t] : kTargetNames)
        if (t == target)
            return text;
    return "auto";
}

bool Logger::enabled(Level level) {
    return static_cast<int>(level) >= g_threshold.load(std::memory_order_relaxed) &&
           level != Level::Off;
}

void Logger::emit(Level level, fmt::string_view format, fmt::format_args args) const {
    Pipeline& p = pipeline();
    if (!p.admit(sourceKey(format.data(), category_), format.data(), level, category_))
        return; // over its rate: not even formatted
    char raw[1024];
    std::size_t size = 0;
    bool cut = false;
    try {
        const auto result = fmt::vformat_to_n(raw, sizeof(raw), format, args);
        size = std::min(result.size, sizeof(raw));
        cut = result.size > sizeof(raw);
    } catch (const std::exception& e) {
        const auto result = fmt::format_to_n(raw, sizeof(raw), "(unformattable: {}) {}", e.what(),
                                             std::string_view(format.data(), format.size()));
        size = std::min(result.size, sizeof(raw));
    }
    p.submit(level, category_, std::string_view(raw, size), cut);
}

Logger& runtime() {
    static Logger l(Category::Runtime);
    return l;
}
Logger& server() {
    static Logger l(Category::Server);
    return l;
}
Logger& config() {
    static Logger l(Category::Config);
    return l;
}
Logger& drivers() {
    static Logger l(Category::Drivers);
    return l;
}
Logger& app() {
    static Logger l(Category::App);
    return l;
}

void configure(const Config& config) {
    g_threshold.store(static_cast<int>(config.level), std::memory_order_relaxed);
    std::shared_ptr<Sink> sink = config.sink;
    if (!sink) {
        const bool journal = config.target == Target::Journal ||
                             (config.target == Target::Auto && stderrIsJournal());
        sink = journal ? std::shared_ptr<Sink>(std::make_shared<JournalSink>())
                       : std::shared_ptr<Sink>(std::make_shared<StderrSink>());
    }
    pipeline().setSink(std::move(sink));
    captureSpdlog();
}

void flush() {
    pipeline().flush();
}

void shutdown() {
    pipeline().stop();
}

PipelineStats stats() {
    return pipeline().stats();
}

} // namespace handd::log

namespace handd::log::detail {

// For the spdlog bridge (spdlog_bridge.cpp): a line already formatted, its source the text.
void forward(Level level, Category category, std::string_view text) {
    if (!Logger::enabled(level))
        return;
    const std::uint64_t hash = std::hash<std::string_view>{}(text);
    Pipeline& p = pipeline();
    if (!p.admit(hash == 0 ? 1 : hash, nullptr, level, category))
        return;
    p.submit(level, category, text);
}

} // namespace handd::log::detail
