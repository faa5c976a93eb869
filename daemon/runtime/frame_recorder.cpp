// Test aid (--record-frames): writes every published Frame, length-delimited, off-thread.
#include "daemon/runtime/frame_recorder.hpp"

#include "wire/framing.hpp"

namespace handd::runtime {

FrameRecorder::FrameRecorder(const std::string& path)
    : report_{"frame recording", {}}
    , sink_(path, logSinkChanges("frame recording")) {
    thread_ = std::thread([this] { writerLoop(); });
}

FrameRecorder::~FrameRecorder() {
    stop();
}

bool FrameRecorder::push(std::shared_ptr<const v1::Frame> frame) {
    if (queue_.tryPush(std::move(frame)))
        return true;
    drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
}

bool FrameRecorder::drainOnce() {
    bool any = false;
    std::string body;
    while (auto frame = queue_.tryPop()) {
        any = true;
        if (sink_.state() == recording::SinkState::Failed) {
            sink_.put({}); // lost, and counted, without serialising it
            continue;
        }
        // Every field but the objects as they came, then every object as the mirror has it.
        objects_.apply(**frame);
        scratch_.CopyFrom(**frame);
        scratch_.clear_objects();
        scratch_.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
        scratch_.clear_objects_base_seq();
        body.clear();
        scratch_.SerializeToString(&body);
        objects_.appendObjects(0, body);
        bytes_.clear();
        wire::appendVarint(body.size(), bytes_);
        bytes_ += body;
        sink_.put(bytes_);
    }
    return any;
}

void FrameRecorder::writerLoop() {
    auto last_flush = std::chrono::steady_clock::now();
    while (!stopping_.load(std::memory_order_acquire)) {
        if (!drainOnce())
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        const auto now = std::chrono::steady_clock::now();
        if (now - last_flush > std::chrono::milliseconds(200)) {
            sink_.flushAvailable();
            last_flush = now;
        }
    }
    while (drainOnce()) {
    }
    sink_.flush();
    sink_.abandon();
    reportStop(report_, sink_, drops_.load(std::memory_order_relaxed));
}

void FrameRecorder::requestStop(std::chrono::steady_clock::time_point deadline) {
    sink_.giveUpAt(deadline);
    stopping_.store(true, std::memory_order_release);
}

void FrameRecorder::stop() {
    if (!stopping_.load(std::memory_order_acquire))
        requestStop(std::chrono::steady_clock::now() + kRecorderStopBudget);
    if (thread_.joinable())
        thread_.join();
}

} // namespace handd::runtime
