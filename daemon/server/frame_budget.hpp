// The bytes of frames all sessions pin, against one budget shared by every shard.
#pragma once

#include <atomic>
#include <cstddef>

namespace handd::server {

// Each session is charged the full size of every frame buffer it holds (queued, waiting or in
// flight), even when other sessions share that buffer: the sum over-estimates what is really
// held, so the real memory stays under the budget too. Lock-free; any thread.
class FrameBudget {
public:
    explicit FrameBudget(std::size_t limit_bytes)
        : limit_(limit_bytes) {}

    // Charges `bytes` if the total stays within the limit.
    bool tryCharge(std::size_t bytes) {
        std::size_t used = used_.load(std::memory_order_relaxed);
        do {
            if (bytes > limit_ || used > limit_ - bytes)
                return false;
        } while (!used_.compare_exchange_weak(used, used + bytes, std::memory_order_relaxed));
        return true;
    }
    void release(std::size_t bytes) { used_.fetch_sub(bytes, std::memory_order_relaxed); }

    std::size_t used() const { return used_.load(std::memory_order_relaxed); }
    std::size_t limit() const { return limit_; }

private:
    std::size_t limit_;
    std::atomic<std::size_t> used_{0};
};

} // namespace handd::server
