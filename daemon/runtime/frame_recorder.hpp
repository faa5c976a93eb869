// Test aid (--record-frames): writes every published Frame, length-delimited, off-thread.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "daemon/runtime/bounded_queue.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::runtime {

// The file holds each Frame as protobuf's delimited format (varint length, bytes), the same
// framing as the socket protocol, so a test compares two runs without a client.
class FrameRecorder {
public:
    explicit FrameRecorder(const std::string& path); // throws std::runtime_error
    ~FrameRecorder();

    void push(std::shared_ptr<const v1::Frame> frame); // loop thread; drops when full
    void stop();
    std::uint64_t drops() const { return drops_.load(std::memory_order_relaxed); }

private:
    void writerLoop();
    bool drainOnce();

    std::FILE* file_ = nullptr;
    BoundedQueue<std::shared_ptr<const v1::Frame>> queue_{1 << 16};
    std::atomic<std::uint64_t> drops_{0};
    std::atomic<bool> running_{true};
    std::thread thread_;
};

} // namespace handd::runtime
