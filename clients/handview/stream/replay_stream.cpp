// Recording playback at the recorded pace, for handview --replay.
#include "clients/handview/stream/replay_stream.hpp"

#include <algorithm>
#include <stdexcept>

#include "clients/handview/stream/scene_tracker.hpp"
#include "handd/scene.hpp"
#include "recording/session/session_recording.hpp"

namespace handd::view {

namespace {

// A recording made at 1 kHz has ticks 1 ms apart; a gap longer than this (the daemon was
// paused, or two recordings were joined) is not waited out.
constexpr std::int64_t kMaxWaitNs = 1'000'000'000;
constexpr std::int64_t kMaxLateNs = 50'000'000;

} // namespace

ReplayStream::ReplayStream(std::string path)
    : path_(std::move(path)) {
    recording::SessionRecordingReader reader(path_); // fails here, not on the thread
    welcome_ = std::make_shared<const v1::Welcome>(reader.welcome());
    thread_ = std::thread([this] { run(); });
}

ReplayStream::~ReplayStream() {
    stop_ = true;
    wake_.notify_all();
    thread_.join();
}

std::shared_ptr<const Snapshot> ReplayStream::latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
}

SourceStatus ReplayStream::status() const {
    std::lock_guard lock(mutex_);
    SourceStatus s;
    s.source = "replay " + path_;
    s.connected = error_.empty();
    s.live = false;
    s.connection = !error_.empty() ? error_
                   : paused_       ? "paused (P)"
                                   : "replaying, pass " + std::to_string(passes_ + 1);
    s.nominal_tick_hz = welcome_->tick_rate_hz();
    const auto d = welcome_->subscription().decimation();
    s.decimation = d == 0 ? 1 : d;
    s.tick_hz = stats_.tickHz();
    s.frame_hz = stats_.frameHz();
    s.frames_dropped = stats_.dropped();
    s.frames_conflated = stats_.conflated();
    s.devices = stats_.devices();
    return s;
}

void ReplayStream::togglePause() {
    paused_ = !paused_;
    wake_.notify_all();
}

bool ReplayStream::sleepUntil(std::int64_t when_ns) {
    std::unique_lock lock(mutex_);
    for (;;) {
        if (stop_)
            return false;
        const std::int64_t now = monotonicNowNs();
        if (!paused_ && now >= when_ns)
            return true;
        const auto wait = paused_ ? std::chrono::nanoseconds(100'000'000)
                                  : std::chrono::nanoseconds(when_ns - now);
        wake_.wait_for(lock, wait);
    }
}

bool ReplayStream::pass() {
    recording::SessionRecordingReader reader(path_);
    v1::ServerMessage m;
    std::optional<std::int64_t> base_tick, base_wall;
    std::optional<std::uint64_t> first_seq;
    std::int64_t shift = 0; // pauses and gaps
    const std::uint32_t decimation = std::max(1u, welcome_->subscription().decimation());
    {
        std::lock_guard lock(mutex_);
        stats_.reset();
    }
    SceneTracker scene; // the recorded scene changes, as the live stream follows them
    scene.reset(welcome_);
    // A recording of a daemon of minor 8 holds object deltas: every object is drawn.
    client::KeptScene objects;
    while (reader.next(m)) {
        if (m.has_event()) {
            if (m.event().has_scene_changed())
                scene.changed(m.event().scene_changed());
            std::lock_guard lock(mutex_);
            stats_.onEvent(m.event());
            continue;
        }
        if (!m.has_frame())
            continue;
        objects.applyAndFill(*m.mutable_frame());
        const std::int64_t tick = m.frame().tick_monotonic_ns();
        if (!base_tick) {
            base_tick = tick;
            base_wall = monotonicNowNs();
            first_seq = m.frame().seq();
        }
        std::int64_t due = *base_wall + shift + (tick - *base_tick);
        if (due - monotonicNowNs() > kMaxWaitNs) { // a gap in the recording: carry on
            shift -= due - monotonicNowNs() - kMaxWaitNs;
            due = monotonicNowNs() + kMaxWaitNs;
        }
        if (!sleepUntil(due))
            return false;
        // Late (a pause, or a slow machine): the schedule moves instead of rushing to catch up.
        if (const std::int64_t late = monotonicNowNs() - due; late > kMaxLateNs)
            shift += late;
        auto snap = std::make_shared<Snapshot>();
        snap->welcome = scene.forFrame(m.frame().seq());
        snap->frame.Swap(m.mutable_frame());
        snap->received_ns = monotonicNowNs();
        snap->first_seq = *first_seq;
        std::lock_guard lock(mutex_);
        snap->number = ++received_;
        stats_.onFrame(snap->frame, snap->received_ns, decimation, std::nullopt);
        latest_ = std::move(snap);
    }
    return true;
}

void ReplayStream::run() {
    try {
        while (pass()) {
            std::lock_guard lock(mutex_);
            ++passes_;
            if (received_ == 0) {
                error_ = "the recording has no frames";
                return;
            }
        }
    } catch (const std::exception& e) {
        std::lock_guard lock(mutex_);
        error_ = e.what();
    }
}

RecordedFrame recordedFrameAfter(const std::string& path, std::uint64_t after) {
    recording::SessionRecordingReader reader(path);
    SceneTracker scene;
    scene.reset(std::make_shared<const v1::Welcome>(reader.welcome()));
    client::KeptScene objects;
    RecordedFrame out;
    out.reached = false;
    v1::ServerMessage m;
    std::optional<std::uint64_t> first;
    std::uint64_t n = 0;
    while (reader.next(m)) {
        if (m.has_event() && m.event().has_scene_changed())
            scene.changed(m.event().scene_changed());
        if (!m.has_frame())
            continue;
        objects.applyAndFill(*m.mutable_frame());
        if (!first)
            first = m.frame().seq();
        out.snapshot.welcome = scene.forFrame(m.frame().seq());
        out.snapshot.frame.Swap(m.mutable_frame());
        out.snapshot.number = ++n;
        if (out.snapshot.frame.seq() - *first >= after) {
            out.reached = true;
            break;
        }
    }
    if (!first)
        throw std::runtime_error("'" + path + "': the recording has no frames");
    out.snapshot.first_seq = *first;
    return out;
}

} // namespace handd::view
