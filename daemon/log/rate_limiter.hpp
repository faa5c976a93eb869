// At most N lines a second from each source (a call site, or one text): lock-free, no allocation.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>

#include "daemon/log/record.hpp"

namespace handd::log {

// Why per source: one flooding message (a client guessing tokens, a device spewing bad
// frames) must not hide the others, and must not cost more than N lines a second.
// Fixed windows of `window_ns`: the first `per_window` lines of a source in a window pass,
// the rest are counted; the writer thread reports the count once the window is over
// (takeSuppressed). Callers of admit() never wait: every step is one atomic operation.
class RateLimiter {
public:
    static constexpr std::size_t kSlots = 256; // distinct sources; more share one slot

    RateLimiter(std::uint32_t per_window, std::int64_t window_ns);

    // `key` names the source (never 0); `format` (may be null) is what the report quotes.
    bool admit(std::uint64_t key, const char* format, Level level, Category category,
               std::int64_t now_ns);

    // A source's lines suppressed in windows that ended before `now_ns` (all of them when
    // `all`), each reported once.
    struct Suppressed {
        std::uint64_t count;
        const char* format; // null: the source had no static text
        Level level;
        Category category;
    };
    void takeSuppressed(std::int64_t now_ns, bool all,
                        const std::function<void(const Suppressed&)>& report);

    std::uint64_t suppressedTotal() const { return suppressed_total_.load(); }

private:
    struct Slot {
        std::atomic<std::uint64_t> key{0};
        std::atomic<const char*> format{nullptr};
        std::atomic<std::uint8_t> level{0};
        std::atomic<std::uint8_t> category{0};
        // window index << 24 | lines admitted in that window
        std::atomic<std::uint64_t> window_count{0};
        std::atomic<std::uint64_t> suppressed{0};
    };
    Slot& slotFor(std::uint64_t key);

    const std::uint32_t per_window_;
    const std::int64_t window_ns_;
    std::array<Slot, kSlots> slots_;
    Slot overflow_; // sources beyond kSlots share it
    std::atomic<std::uint64_t> suppressed_total_{0};
};

} // namespace handd::log
