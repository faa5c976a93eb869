// A bounded lock-free multi-producer multi-consumer queue (Vyukov's array queue).
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <utility>

namespace handd::runtime {

// Why lock-free: the loop thread pops control requests and device threads push recorder
// samples; neither may wait on a mutex another thread holds. Capacity is a power of two.
// tryPush fails (returns false) when full: callers count the drop and go on.
template <typename T> class BoundedQueue {
public:
    explicit BoundedQueue(std::size_t capacity_pow2)
        : mask_(capacity_pow2 - 1)
        , cells_(std::make_unique<Cell[]>(capacity_pow2)) {
        for (std::size_t i = 0; i < capacity_pow2; ++i)
            cells_[i].seq.store(i, std::memory_order_relaxed);
    }

    bool tryPush(T value) {
        std::size_t pos = tail_.load(std::memory_order_relaxed);
        for (;;) {
            Cell& cell = cells_[pos & mask_];
            const std::size_t seq = cell.seq.load(std::memory_order_acquire);
            const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
            if (diff == 0) {
                if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                    cell.value = std::move(value);
                    cell.seq.store(pos + 1, std::memory_order_release);
                    return true;
                }
            } else if (diff < 0) {
                return false;
            } else {
                pos = tail_.load(std::memory_order_relaxed);
            }
        }
    }

    std::optional<T> tryPop() {
        std::size_t pos = head_.load(std::memory_order_relaxed);
        for (;;) {
            Cell& cell = cells_[pos & mask_];
            const std::size_t seq = cell.seq.load(std::memory_order_acquire);
            const auto diff =
                static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos + 1);
            if (diff == 0) {
                if (head_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                    std::optional<T> out(std::move(cell.value));
                    cell.seq.store(pos + mask_ + 1, std::memory_order_release);
                    return out;
                }
            } else if (diff < 0) {
                return std::nullopt;
            } else {
                pos = head_.load(std::memory_order_relaxed);
            }
        }
    }

private:
    struct Cell {
        std::atomic<std::size_t> seq{0};
        T value{};
    };
    const std::size_t mask_;
    std::unique_ptr<Cell[]> cells_;
    alignas(64) std::atomic<std::size_t> tail_{0};
    alignas(64) std::atomic<std::size_t> head_{0};
};

} // namespace handd::runtime
