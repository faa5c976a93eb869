// Writes every raw device sample and the loop's tick schedule to a recording, off-thread.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "daemon/queue/bounded_queue.hpp"
#include "daemon/runtime/recorder_report.hpp"
#include "recording/input/input_format.hpp"
#include "recording/input/input_writer.hpp"

namespace handd::runtime {

// Device threads and the loop push into bounded lock-free queues and never wait: a full
// queue drops the record and counts it. One writer thread drains them into the file, through
// a RecordSink whose every write is checked and whose waits are bounded (record_sink.hpp):
// a failed file, or one that stalls, costs records (counted in drops()), never a thread.
class InputRecorder {
public:
    // Throws std::runtime_error naming the file when it cannot be opened (a FIFO without
    // a reader among the reasons: it is refused, not waited for).
    // `start`: the run's start records (scene, params, hand, calibration, placement), written
    // after the header before the writer takes anything queued, so that they come before the
    // first sample whatever the threads do (docs/recording.md, the order of a recording).
    using StartRecords = std::vector<std::pair<recording::RecordType, std::string>>;
    InputRecorder(const std::string& path, const recording::InputRecordingHeader& header,
                  const StartRecords& start = {});
    ~InputRecorder(); // stop()

    // Device threads. Push before publishing the sample to its slot: then any tick that
    // uses a sample was queued after it (the writer relies on it, see writerLoop).
    // `hand`: whose device; hand 1's exist when the header names a second hand.
    void glove(int hand, const drivers::GloveSample& sample);
    void tracker(int hand, const drivers::TrackerSample& sample);
    // Loop thread.
    void tick(const recording::TickRecord& tick);
    void blob(recording::RecordType type, std::string payload); // scene, params, control

    // Any thread: the writer takes what is queued until `deadline`, then gives up; what it
    // could not write is counted and said by stop().
    void requestStop(std::chrono::steady_clock::time_point deadline);
    // Joins the writer (requestStop(now + kStopBudget) first unless requested), closes the
    // file and logs what was written and lost.
    void stop();
    // Records lost: dropped by a full queue, or taken and not written (the file failed,
    // stalled past the stop, or the record was cut).
    std::uint64_t drops() const {
        return drops_.load(std::memory_order_relaxed) + writer_.sink().recordsLost();
    }
    std::uint64_t written() const { return writer_.sink().recordsWritten(); }
    const recording::RecordSink& sink() const { return writer_.sink(); }
    const RecorderReport& report() const { return report_; } // after stop()

private:
    struct LoopItem {
        recording::RecordType type = recording::RecordType::Tick;
        recording::TickRecord tick;
        std::string payload;
    };

    void writerLoop();
    bool drainOnce();

    RecorderReport report_;
    recording::InputRecordingWriter writer_;
    queue::BoundedQueue<drivers::GloveSample> gloves_{4096};
    queue::BoundedQueue<drivers::TrackerSample> trackers_{4096};
    // Hand 1's, made only for a two-hand recording.
    std::unique_ptr<queue::BoundedQueue<drivers::GloveSample>> gloves_1_;
    std::unique_ptr<queue::BoundedQueue<drivers::TrackerSample>> trackers_1_;
    queue::BoundedQueue<LoopItem> loop_{1 << 15};
    std::vector<LoopItem> items_; // writer thread: one pass's loop items
    std::atomic<std::uint64_t> drops_{0};
    std::atomic<bool> stopping_{false};
    std::thread thread_;
};

} // namespace handd::runtime
