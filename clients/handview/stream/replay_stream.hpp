// Frames from a handlog recording, paced by their tick times on their own thread, looping.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "clients/handview/stream/frame_source.hpp"
#include "clients/handview/stream/frame_stats.hpp"

namespace handd::view {

class ReplayStream : public FrameSource {
public:
    // Throws std::runtime_error when the file is not a recording.
    explicit ReplayStream(std::string path);
    ~ReplayStream() override;

    std::shared_ptr<const Snapshot> latest() const override;
    SourceStatus status() const override;
    void togglePause() override;

private:
    void run();
    bool pass(); // once through the file; false: stop
    bool sleepUntil(std::int64_t when_ns);

    std::string path_;
    std::shared_ptr<const v1::Welcome> welcome_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> paused_{false};
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::shared_ptr<const Snapshot> latest_;
    FrameStats stats_;
    std::uint64_t received_ = 0, passes_ = 0;
    std::string error_;
    std::thread thread_;
};

// The frame a snapshot of a recording draws: the first whose seq is at least `after`
// ticks past the recording's first frame (the last one if the recording is shorter:
// `reached` false then). Throws when the file is not a recording or has no frame.
struct RecordedFrame {
    Snapshot snapshot;
    bool reached = true;
};
RecordedFrame recordedFrameAfter(const std::string& path, std::uint64_t after);

} // namespace handd::view
