// A wait-free latest-value slot (triple buffer): one writer thread, one reader thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace handd::runtime {

// Why a triple buffer and not a seqlock: a seqlock's reader copies memory the writer may be
// writing, which is a data race in C++ unless every word is atomic; here the writer and the
// reader never touch the same buffer, the hand-over is one atomic exchange, and neither side
// ever waits or retries. The reader always gets the newest complete value.
template <typename T> class LatestSlot {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    // Writer thread only.
    void write(const T& value) {
        buffers_[back_] = value;
        const std::uint8_t old =
            middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
        back_ = old & kIndex;
    }

    // Reader thread only. Returns true when a value newer than the last read arrived; `out`
    // then holds it, else `out` is untouched.
    bool read(T& out) {
        if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0)
            return false;
        const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
        front_ = old & kIndex;
        out = buffers_[front_];
        return true;
    }

private:
    static constexpr std::uint8_t kIndex = 0x3;
    static constexpr std::uint8_t kFresh = 0x4;

    std::array<T, 3> buffers_{};
    std::atomic<std::uint8_t> middle_{1}; // index of the hand-over buffer (+ kFresh)
    alignas(64) std::uint8_t back_ = 0;   // writer's
    alignas(64) std::uint8_t front_ = 2;  // reader's
};

} // namespace handd::runtime
