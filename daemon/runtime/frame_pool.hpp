// A small ring of Frames reused once every holder has let go, so a warm loop allocates nothing.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include "handd/v1/handd.pb.h"

namespace handd::runtime {

// The loop fills a frame and publishes a shared_ptr to it; the server's sessions hold it
// until written. A frame whose only owner is the ring is free again. When every frame is
// still held (a slow client queue), this tick allocates a fresh one instead of waiting.
class FramePool {
public:
    static constexpr std::size_t kSize = 16;

    std::shared_ptr<v1::Frame> acquire() {
        for (std::size_t n = 0; n < kSize; ++n) {
            std::shared_ptr<v1::Frame>& frame = ring_[next_];
            next_ = (next_ + 1) % kSize;
            if (!frame) {
                frame = std::make_shared<v1::Frame>();
                return frame;
            }
            if (frame.use_count() == 1) {
                // The last other owner released with a release decrement; this fence makes
                // its reads of the frame happen before our writes.
                std::atomic_thread_fence(std::memory_order_acquire);
                return frame;
            }
        }
        ++allocations_;
        return std::make_shared<v1::Frame>();
    }

    std::uint64_t allocations() const { return allocations_; }

private:
    std::array<std::shared_ptr<v1::Frame>, kSize> ring_{};
    std::size_t next_ = 0;
    std::uint64_t allocations_ = 0;
};

} // namespace handd::runtime
