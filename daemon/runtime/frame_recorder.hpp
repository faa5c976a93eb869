// Test aid (--record-frames): writes every published Frame, length-delimited, off-thread,
// each listing every object.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "daemon/queue/bounded_queue.hpp"
#include "daemon/runtime/recorder_report.hpp"
#include "handd/v1/handd.pb.h"
#include "recording/input/record_sink.hpp"
#include "wire/object_mirror.hpp"

namespace handd::runtime {

// The file holds each Frame as protobuf's delimited format (varint length, bytes), the same
// framing as the socket protocol, so a test compares two runs without a client. Written
// through a RecordSink like the input recording: every write checked, every wait bounded.
// The loop's frames list only the objects that changed (docs/protocol.md, Object deltas);
// the writer applies them to its ObjectMirror and writes each frame with every object
// (OBJECTS_SCOPE_COMPLETE), so a reader needs no deltas. A frame lost to a full queue
// breaks that chain: push() says so, and the loop gives the next one with every object.
class FrameRecorder {
public:
    explicit FrameRecorder(const std::string& path); // throws std::runtime_error
    ~FrameRecorder();                                // stop()

    // Loop thread; false when the queue was full (the frame is lost, and counted).
    bool push(std::shared_ptr<const v1::Frame> frame);
    void requestStop(std::chrono::steady_clock::time_point deadline); // see InputRecorder
    void stop();
    std::uint64_t drops() const {
        return drops_.load(std::memory_order_relaxed) + sink_.recordsLost();
    }
    const recording::RecordSink& sink() const { return sink_; }
    const RecorderReport& report() const { return report_; } // after stop()

private:
    void writerLoop();
    bool drainOnce();

    RecorderReport report_;
    recording::RecordSink sink_;
    queue::BoundedQueue<std::shared_ptr<const v1::Frame>> queue_{1 << 16};
    std::string bytes_;          // writer thread: one frame, delimited
    wire::ObjectMirror objects_; // writer thread
    v1::Frame scratch_;          // writer thread: a frame without its objects
    std::atomic<std::uint64_t> drops_{0};
    std::atomic<bool> stopping_{false};
    std::thread thread_;
};

} // namespace handd::runtime
