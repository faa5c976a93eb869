// A bounded lock-free queue of log records, filled in place: a full queue refuses, never waits.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>

#include "daemon/log/record.hpp"

namespace handd::log {

// Many producers (the loop, io threads, device threads), one consumer (the writer). A
// producer claims a cell with one compare-and-swap on the tail, writes the record straight
// into it and publishes it with the cell's sequence number (the array queue D. Vyukov
// described), so the loop thread never takes a lock to log. Capacity is a power of two.
class RecordQueue {
public:
    explicit RecordQueue(std::size_t capacity_pow2)
        : mask_(capacity_pow2 - 1)
        , cells_(std::make_unique<Cell[]>(capacity_pow2)) {
        for (std::size_t i = 0; i < capacity_pow2; ++i)
            cells_[i].seq.store(i, std::memory_order_relaxed);
    }

    std::size_t capacity() const { return mask_ + 1; }

    // fill(Record&) writes the record in its cell; false (fill not called) when full.
    template <typename Fill> bool tryPush(Fill&& fill) {
        std::size_t pos = tail_.load(std::memory_order_relaxed);
        for (;;) {
            Cell& cell = cells_[pos & mask_];
            const std::size_t seq = cell.seq.load(std::memory_order_acquire);
            const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
            if (diff == 0) {
                if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                    fill(cell.record);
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

    // The single consumer.
    bool tryPop(Record& out) {
        const std::size_t pos = head_.load(std::memory_order_relaxed);
        Cell& cell = cells_[pos & mask_];
        const std::size_t seq = cell.seq.load(std::memory_order_acquire);
        if (seq != pos + 1)
            return false;
        out = cell.record;
        cell.seq.store(pos + mask_ + 1, std::memory_order_release);
        head_.store(pos + 1, std::memory_order_relaxed);
        return true;
    }

private:
    struct Cell {
        std::atomic<std::size_t> seq{0};
        Record record;
    };
    const std::size_t mask_;
    std::unique_ptr<Cell[]> cells_;
    alignas(64) std::atomic<std::size_t> tail_{0};
    alignas(64) std::atomic<std::size_t> head_{0};
};

} // namespace handd::log
