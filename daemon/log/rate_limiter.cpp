// At most N lines a second from each source: fixed windows counted in one atomic word.
#include "daemon/log/rate_limiter.hpp"

namespace handd::log {
namespace {

constexpr int kCountBits = 24;
constexpr std::uint64_t kCountMask = (std::uint64_t{1} << kCountBits) - 1;

std::uint64_t mix(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    return x;
}

} // namespace

RateLimiter::RateLimiter(std::uint32_t per_window, std::int64_t window_ns)
    : per_window_(per_window)
    , window_ns_(window_ns) {}

RateLimiter::Slot& RateLimiter::slotFor(std::uint64_t key) {
    const std::size_t start = mix(key) % kSlots;
    for (std::size_t probe = 0; probe < kSlots; ++probe) {
        Slot& slot = slots_[(start + probe) % kSlots];
        std::uint64_t seen = slot.key.load(std::memory_order_acquire);
        if (seen == key)
            return slot;
        if (seen == 0 && slot.key.compare_exchange_strong(seen, key, std::memory_order_acq_rel))
            return slot;
        if (seen == key) // another thread claimed it for the same key meanwhile
            return slot;
    }
    return overflow_;
}

bool RateLimiter::admit(std::uint64_t key, const char* format, Level level, Category category,
                        std::int64_t now_ns) {
    Slot& slot = slotFor(key);
    const auto window = static_cast<std::uint64_t>(now_ns / window_ns_);
    std::uint64_t state = slot.window_count.load(std::memory_order_relaxed);
    for (;;) {
        const std::uint64_t w = state >> kCountBits;
        const std::uint64_t count = state & kCountMask;
        std::uint64_t next = 0;
        if (w < window)
            next = (window << kCountBits) | 1;
        else if (count < per_window_)
            next = state + 1;
        else
            break;
        if (slot.window_count.compare_exchange_weak(state, next, std::memory_order_relaxed))
            return true;
    }
    // What the report quotes: the latest suppressed line's source (the same in a slot of
    // its own; the overflow slot quotes one of its sources).
    slot.format.store(format, std::memory_order_relaxed);
    slot.level.store(static_cast<std::uint8_t>(level), std::memory_order_relaxed);
    slot.category.store(static_cast<std::uint8_t>(category), std::memory_order_relaxed);
    slot.suppressed.fetch_add(1, std::memory_order_release);
    suppressed_total_.fetch_add(1, std::memory_order_relaxed);
    return false;
}

void RateLimiter::takeSuppressed(std::int64_t now_ns, bool all,
                                 const std::function<void(const Suppressed&)>& report) {
    const auto window = static_cast<std::uint64_t>(now_ns / window_ns_);
    auto take = [&](Slot& slot) {
        if (slot.suppressed.load(std::memory_order_acquire) == 0)
            return;
        const std::uint64_t w = slot.window_count.load(std::memory_order_relaxed) >> kCountBits;
        if (!all && w >= window)
            return; // its window is still open: more may come, report them together
        const std::uint64_t n = slot.suppressed.exchange(0, std::memory_order_acq_rel);
        if (n == 0)
            return;
        report({n, slot.format.load(std::memory_order_relaxed),
                static_cast<Level>(slot.level.load(std::memory_order_relaxed)),
                static_cast<Category>(slot.category.load(std::memory_order_relaxed))});
    };
    for (Slot& slot : slots_)
        take(slot);
    take(overflow_);
}

} // namespace handd::log
