// One log line as it crosses from the caller to the writer thread: fixed size, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace handd::log {

enum class Level : std::uint8_t { Trace, Debug, Info, Warn, Error, Critical, Off };

// Where a line comes from; the journal field HANDD_CATEGORY and the stderr prefix.
enum class Category : std::uint8_t { Runtime, Server, Config, Drivers, App };
inline constexpr std::size_t kCategoryCount = 5;

std::string_view categoryName(Category category);
std::string_view levelName(Level level);
// "trace" .. "critical", "off"; false when unknown.
bool levelFromName(std::string_view name, Level& level);
// syslog(3) priorities, as the journal wants them: critical 2 .. debug 7.
int syslogPriority(Level level);

// Escaped text (log/escape.hpp) already, cut at kMaxText bytes.
struct Record {
    static constexpr std::size_t kMaxText = 480;
    std::int64_t wall_ns = 0;
    Level level = Level::Info;
    Category category = Category::App;
    std::uint16_t length = 0;
    char text[kMaxText];

    std::string_view view() const { return {text, length}; }
};

} // namespace handd::log
