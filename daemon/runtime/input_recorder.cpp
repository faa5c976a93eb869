// Writes every raw device sample and the loop's tick schedule to a recording, off-thread.
#include "daemon/runtime/input_recorder.hpp"

#include <chrono>
#include <vector>

namespace handd::runtime {

using recording::RecordType;

InputRecorder::InputRecorder(const std::string& path, const recording::InputRecordingHeader& header,
                             const StartRecords& start)
    : report_{"input recording", {}}
    , writer_(path, header, logSinkChanges("input recording")) {
    for (const auto& [type, payload] : start)
        writer_.write(type, payload);
    items_.reserve(1024);
    if (!header.more_hands.empty()) {
        gloves_1_ = std::make_unique<queue::BoundedQueue<drivers::GloveSample>>(4096);
        trackers_1_ = std::make_unique<queue::BoundedQueue<drivers::TrackerSample>>(4096);
    }
    thread_ = std::thread([this] { writerLoop(); });
}

InputRecorder::~InputRecorder() {
    stop();
}

void InputRecorder::glove(int hand, const drivers::GloveSample& sample) {
    auto& queue = hand == 0 || !gloves_1_ ? gloves_ : *gloves_1_;
    if (!queue.tryPush(sample))
        drops_.fetch_add(1, std::memory_order_relaxed);
}

void InputRecorder::tracker(int hand, const drivers::TrackerSample& sample) {
    auto& queue = hand == 0 || !trackers_1_ ? trackers_ : *trackers_1_;
    if (!queue.tryPush(sample))
        drops_.fetch_add(1, std::memory_order_relaxed);
}

void InputRecorder::tick(const recording::TickRecord& tick) {
    if (!loop_.tryPush(LoopItem{RecordType::Tick, tick, {}}))
        drops_.fetch_add(1, std::memory_order_relaxed);
}

void InputRecorder::blob(RecordType type, std::string payload) {
    if (!loop_.tryPush(LoopItem{type, {}, std::move(payload)}))
        drops_.fetch_add(1, std::memory_order_relaxed);
}

// One pass. The loop's items are taken first, the device queues drained after: every tick
// taken was queued after the samples it names, so those samples are in the device queues
// by now and land in the file before the tick. A reader can then replay in one pass.
// A write may wait for the file (a full FIFO) until the stop's give-up time; meanwhile the
// queues fill and drop, counted, and no producer waits.
bool InputRecorder::drainOnce() {
    items_.clear();
    while (auto item = loop_.tryPop())
        items_.push_back(std::move(*item));
    bool any = !items_.empty();
    while (auto s = gloves_.tryPop()) {
        writer_.write(RecordType::Glove, recording::encodeGlove(*s));
        any = true;
    }
    while (auto s = trackers_.tryPop()) {
        writer_.write(RecordType::Tracker, recording::encodeTracker(*s));
        any = true;
    }
    if (gloves_1_) {
        while (auto s = gloves_1_->tryPop()) {
            writer_.write(RecordType::HandGlove,
                          recording::encodeOfHand(1, recording::encodeGlove(*s)));
            any = true;
        }
        while (auto s = trackers_1_->tryPop()) {
            writer_.write(RecordType::HandTracker,
                          recording::encodeOfHand(1, recording::encodeTracker(*s)));
            any = true;
        }
    }
    for (const LoopItem& item : items_) {
        if (item.type == RecordType::Tick)
            writer_.write(RecordType::Tick, recording::encodeTick(item.tick));
        else
            writer_.write(item.type, item.payload);
    }
    return any;
}

void InputRecorder::writerLoop() {
    auto last_flush = std::chrono::steady_clock::now();
    while (!stopping_.load(std::memory_order_acquire)) {
        if (!drainOnce())
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        // Flushing now and then bounds what a crash loses; the reader stops at a cut record.
        const auto now = std::chrono::steady_clock::now();
        if (now - last_flush > std::chrono::milliseconds(200)) {
            writer_.flushAvailable();
            last_flush = now;
        }
    }
    // The producers have stopped: what they queued goes out, until the give-up time.
    while (drainOnce()) {
    }
    writer_.flush();
    writer_.sink().abandon();
    reportStop(report_, writer_.sink(), drops_.load(std::memory_order_relaxed));
}

void InputRecorder::requestStop(std::chrono::steady_clock::time_point deadline) {
    writer_.sink().giveUpAt(deadline);
    stopping_.store(true, std::memory_order_release);
}

void InputRecorder::stop() {
    if (!stopping_.load(std::memory_order_acquire))
        requestStop(std::chrono::steady_clock::now() + kRecorderStopBudget);
    if (thread_.joinable())
        thread_.join();
}

} // namespace handd::runtime
