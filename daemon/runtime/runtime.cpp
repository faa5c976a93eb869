// The fixed-rate loop: a tick source in, model step, one Frame out per tick; controls between.
#include "daemon/runtime/runtime.hpp"

#include <algorithm>
#include <cstring>

#include "config/config_error.hpp"
#include "daemon/log/log.hpp"
#include "daemon/runtime/frame_recorder.hpp"
#include "daemon/runtime/input_recorder.hpp"
#include "daemon/runtime/live_source.hpp"
#include "daemon/runtime/model_record.hpp"
#include "daemon/runtime/replay_source.hpp"
#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "os/clock.hpp"
#include "os/thread_priority.hpp"

namespace handd::runtime {

using recording::RecordType;

std::optional<model::GloveLayout> layoutFromName(std::string_view name) {
    for (auto layout : {model::GloveLayout::CyberGlove18, model::GloveLayout::CyberGlove22,
                        model::GloveLayout::FiveDT5, model::GloveLayout::FiveDT14})
        if (model::layoutName(layout) == name)
            return layout;
    return std::nullopt;
}

namespace {

std::unique_ptr<LiveSource> liveSource(std::unique_ptr<drivers::GloveDriver> glove,
                                       std::unique_ptr<drivers::TrackerDriver> tracker) {
    return std::make_unique<LiveSource>(std::move(glove), std::move(tracker));
}

} // namespace

Runtime::Runtime(RuntimeConfig config, std::unique_ptr<drivers::GloveDriver> glove,
                 std::unique_ptr<drivers::TrackerDriver> tracker)
    : Runtime(std::move(config), liveSource(std::move(glove), std::move(tracker))) {}

Runtime::Runtime(RuntimeConfig config, std::vector<HandDevices> hands)
    : Runtime(std::move(config), std::make_unique<LiveSource>(std::move(hands))) {}

Runtime::Runtime(RuntimeConfig config, recording::InputRecording recording)
    : Runtime(std::move(config), std::make_unique<ReplaySource>(std::move(recording))) {}

Runtime::Runtime(RuntimeConfig config, std::unique_ptr<TickSource> source)
    : config_(std::move(config))
    , source_(std::move(source))
    , live_(dynamic_cast<LiveSource*>(source_.get()))
    , hand_count_(source_->handCount())
    , model_(config_.model) {
    model_.hand_count = hand_count_;
    events_.setHandCount(hand_count_);
    for (int h = 0; h < hand_count_; ++h) {
        HandRun& run = hands_[static_cast<std::size_t>(h)];
        run.glove_spec = source_->glove(h).spec;
        run.tracker_spec = source_->tracker(h).spec;
        run.glove_link = &source_->gloveHealth(h) != &drivers::linklessHealth();
        run.tracker_link = &source_->trackerHealth(h) != &drivers::linklessHealth();
        run.placement = config_.tracker_placements[static_cast<std::size_t>(h)];
        const std::string where = live_ ? live_->gloveDriver(h).spec() : std::string("recording");
        const std::string layout_name = source_->gloveLayout(h);
        const auto layout = layoutFromName(layout_name);
        if (!layout)
            throw std::runtime_error(where + ": unknown glove layout '" + layout_name + "'");
        if (source_->gloveChannels(h) != model::channelCount(*layout))
            throw std::runtime_error(where + ": " + std::to_string(source_->gloveChannels(h)) +
                                     " channels, but layout " + layout_name + " has " +
                                     std::to_string(model::channelCount(*layout)));
        run.calibration = model::Calibration::defaults(*layout);
        if (const auto& given = config_.calibrations[static_cast<std::size_t>(h)]) {
            if (given->layout != *layout)
                throw config::ConfigError("calibration: layout " +
                                          std::string(model::layoutName(given->layout)) + ", but " +
                                          where + " is a " + layout_name);
            run.calibration = *given;
        }
    }
    if (!live_) {
        const auto& header = dynamic_cast<ReplaySource&>(*source_).header();
        if (header.tick_rate_hz > 0.0)
            config_.rate_hz = header.tick_rate_hz;
    }
    applyScene(config_.scene);
    // A recording's own scene and parameters, its first steps, replace these now, so that
    // welcome() shows the recorded scene before the first tick.
    source_->prepare(*this);
}

Runtime::~Runtime() {
    stop();
}

void Runtime::setPublishers(Publishers publishers) {
    publishers_ = std::move(publishers);
    events_.setPublisher(publishers_.event);
    events_.setEncodedPublisher(publishers_.encoded_event);
}

// A file that cannot be opened (a FIFO without a reader among the reasons) is a start-up
// error naming the flag and the file, exit 2: handd never waits in open() for a reader.
void Runtime::startRecorders() {
    const auto open = [](const char* flag, const auto& make) {
        try {
            make();
        } catch (const std::runtime_error& e) {
            throw config::ConfigError(std::string(flag) + " " + e.what());
        }
    };
    if (!config_.record_frames.empty())
        open("--record-frames",
             [this] { frame_recorder_ = std::make_unique<FrameRecorder>(config_.record_frames); });
    if (!config_.record_input.empty() && live_)
        open("--record-input", [this] { startInputRecorder(); });
}

void Runtime::startInputRecorder() {
    recording::InputRecordingHeader header;
    header.glove_spec = live_->gloveDriver().spec();
    header.glove_layout = live_->gloveLayout();
    header.channel_count = static_cast<std::uint16_t>(live_->gloveChannels());
    header.tracker_spec = live_->trackerDriver().spec();
    header.tick_rate_hz = config_.rate_hz;
    header.scene_source = config_.scene_source;
    for (int h = 1; h < hand_count_; ++h)
        header.more_hands.push_back({live_->gloveDriver(h).spec(), live_->gloveLayout(h),
                                     static_cast<std::uint16_t>(live_->gloveChannels(h)),
                                     live_->trackerDriver(h).spec()});
    // The run's starting scene and parameters, so a replay starts where this run did, then
    // hand 0's records as a one-hand run writes them and hand 1's tagged with their hand: all
    // in the file before the first sample (the recorder writes them before it takes any).
    InputRecorder::StartRecords start;
    v1::Scene scene;
    for (const auto& object : state_.objects)
        messages::toProto(object, *scene.add_objects());
    start.emplace_back(RecordType::Scene, scene.SerializeAsString());
    v1::Params params;
    messages::toProto(model_.params, params);
    start.emplace_back(RecordType::Params, params.SerializeAsString());
    for (int h = 0; h < hand_count_; ++h) {
        start.push_back(handRecord(h));
        const HandRun& run = hands_[static_cast<std::size_t>(h)];
        if (h == 0) {
            start.emplace_back(RecordType::Calibration, encodeCalibration(run.calibration));
            start.emplace_back(RecordType::Placement, encodePlacement(run.placement));
        } else {
            start.emplace_back(RecordType::HandCalibration,
                               recording::encodeOfHand(h, encodeCalibration(run.calibration)));
            start.emplace_back(RecordType::HandPlacement,
                               recording::encodeOfHand(h, encodePlacement(run.placement)));
        }
    }
    input_recorder_ = std::make_unique<InputRecorder>(config_.record_input, header, start);
    live_->record(input_recorder_.get());
}

// A hand's geometry in force, as the input recording's record of it.
std::pair<RecordType, std::string> Runtime::handRecord(int hand) const {
    const std::string payload = encodeHand(model_.hands[static_cast<std::size_t>(hand)]);
    if (hand == 0)
        return {RecordType::Hand, payload};
    return {RecordType::HandGeometry, recording::encodeOfHand(hand, payload)};
}

void Runtime::recordHand(int hand) {
    auto [type, payload] = handRecord(hand);
    input_recorder_->blob(type, std::move(payload));
}

void Runtime::start() {
    if (running_.exchange(true))
        return;
    startRecorders();
    source_->start();
    thread_ = std::thread([this] { loop(); });
}

// The recorders get kRecorderStopBudget from the start of the stop to write what they hold;
// both are told before either is joined, so two stalled files cost that time once.
void Runtime::stop() {
    const auto recorders_until = std::chrono::steady_clock::now() + kRecorderStopBudget;
    stopping_.store(true);
    running_.store(false);
    if (thread_.joinable())
        thread_.join();
    source_->stop();
    if (input_recorder_)
        input_recorder_->requestStop(recorders_until);
    if (frame_recorder_)
        frame_recorder_->requestStop(recorders_until);
    if (input_recorder_)
        input_recorder_->stop();
    if (frame_recorder_)
        frame_recorder_->stop();
    // Anyone still waiting for a control gets an answer rather than a timeout.
    while (auto request = controls_.tryPop()) {
        v1::ControlReply reply;
        reply.set_request_id((*request)->control.request_id());
        reply.set_message("the daemon is stopping");
        (*request)->reply.set_value(reply);
    }
}

bool Runtime::finished() {
    return finished_.load();
}

std::string Runtime::recordingProblem() const {
    std::string out;
    for (const RecorderReport* r : {input_recorder_ ? &input_recorder_->report() : nullptr,
                                    frame_recorder_ ? &frame_recorder_->report() : nullptr})
        if (r != nullptr && !r->problem.empty())
            out += (out.empty() ? "" : "; ") + r->problem;
    return out;
}

std::string Runtime::replayEndNote() const {
    const auto* replay = dynamic_cast<const ReplaySource*>(source_.get());
    if (replay == nullptr || !replay->truncated())
        return {};
    return " (the recording is truncated: " + replay->truncationText() + ")";
}

LoopSnapshot Runtime::snapshot() {
    std::lock_guard lock(snapshot_readers_);
    snapshot_slot_.read(snapshot_last_);
    return snapshot_last_;
}

// Real-time priority for the loop thread: on a busy machine the scheduler otherwise lets
// other work delay a tick by milliseconds. Refused without CAP_SYS_NICE or an RLIMIT_RTPRIO
// allowance; the loop then runs at normal priority, which is said once.
static void raiseLoopPriority(int priority) {
    if (priority <= 0)
        return;
    if (const int err = os::raiseThreadToFifo(priority); err != 0)
        log::runtime().warn("loop: SCHED_FIFO priority {} refused ({}); running at normal "
                            "priority, expect more jitter under load",
                            priority, std::strerror(err));
    else
        log::runtime().info("loop: SCHED_FIFO priority {}", priority);
}

// Absolute deadlines start + k·period, so lateness never accumulates. A live source skips
// deadlines that passed while the loop was more than a period late (counted as missed; the
// model time jumps with them); a recording runs every tick it holds.
// Whatever escapes a tick (a bug, an allocation failure) stops the loop, not the process:
// it is reported, and the daemon's main thread sees failure() and exits with status 1.
void Runtime::loop() {
    try {
        runLoop();
    } catch (const std::exception& e) {
        std::lock_guard lock(failure_mutex_);
        failure_ = e.what();
    } catch (...) {
        std::lock_guard lock(failure_mutex_);
        failure_ = "unknown exception";
    }
    if (!failure().empty()) {
        log::runtime().critical("loop stopped: {}", failure());
        running_.store(false);
        finished_.store(true);
    }
}

std::string Runtime::failure() {
    std::lock_guard lock(failure_mutex_);
    return failure_;
}

// The loop says when it misses more than 1% of its ticks, at most every 10 s: a scene too
// big for the rate, or a machine too busy, shows in the log and not only in the status.
void Runtime::warnIfLate(const LoopSnapshot& s) {
    const std::uint64_t missed = s.missed - std::min(s.missed, late_missed_);
    late_missed_ = s.missed;
    const double window_ticks = s.measured_rate_hz > 0.0 ? s.measured_rate_hz : config_.rate_hz;
    if (static_cast<double>(missed) <= 0.01 * std::max(window_ticks, 100.0))
        return;
    const std::int64_t now = os::monotonicNs();
    if (late_warned_ns_ != 0 && now - late_warned_ns_ < 10'000'000'000)
        return;
    late_warned_ns_ = now;
    log::runtime().warn("loop running late: {} ticks missed in the last window, {:.0f} of {:.0f} "
                        "Hz, {} objects in the scene",
                        missed, s.measured_rate_hz, config_.rate_hz, state_.objects.size());
}

void Runtime::runLoop() {
    os::nameThread("handd-loop");
    raiseLoopPriority(config_.realtime_priority);
    const auto period_ns = static_cast<std::int64_t>(1e9 / config_.rate_hz);
    const std::int64_t start_ns = os::monotonicNs();
    std::int64_t deadline = start_ns;
    stats_.start(start_ns);
    while (running_.load(std::memory_order_relaxed)) {
        os::sleepUntilNs(deadline);
        const std::int64_t woke = os::monotonicNs();
        const std::int64_t late = woke - deadline;
        stats_.woke(late);
        if (late > period_ns && source_->live()) {
            const std::int64_t skipped = late / period_ns;
            stats_.skipped(static_cast<std::uint64_t>(skipped));
            deadline += skipped * period_ns;
        }

        applyPendingControls();
        const double time_s = static_cast<double>(deadline - start_ns) * 1e-9;
        TickInputs in;
        if (!source_->next(deadline, time_s, in, *this)) {
            finished_.store(true);
            publishSnapshot(woke);
            break;
        }
        tickOnce(in);
        if (config_.fail_after_ticks != 0 && seq_ >= config_.fail_after_ticks)
            throw std::runtime_error("test aid: failure injected at tick " + std::to_string(seq_));
        if (input_recorder_)
            input_recorder_->tick(recording::TickRecord{
                result_.tick, in.time_s, in.tick_ns, in.hands[0].glove.seq, in.hands[0].tracker.seq,
                in.hands[1].glove.seq, in.hands[1].tracker.seq,
                static_cast<std::uint8_t>(hand_count_)});
        const std::int64_t now = source_->live() ? in.tick_ns : woke;
        if (stats_.ticked(now))
            publishSnapshot(now);
        heartbeat_.store(heartbeat_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        deadline += period_ns;
    }
    running_.store(false);
}

// Hand h's model input of this tick: its tracker placed (and filtered), its glove calibrated,
// and the timing its frame reports. The drivers' states are atomics: reading them here is how
// a loss reaches the very next frame, before its Event has been drained.
void Runtime::measureHand(int h, const TickInputs& in) {
    const auto streaming = drivers::DeviceState::Streaming;
    const auto k = static_cast<std::size_t>(h);
    HandRun& run = hands_[k];
    const HandInputs& samples = in.hands[k];
    model::TickInput& input = inputs_[k];
    input.time_s = in.time_s;
    const TrackerPoses tracker = run.tracker.place(run.placement, model_.params, samples.tracker);
    input.world_from_tracker = tracker.used;
    if (samples.glove.seq != 0)
        input.measured = model::calibrate(
            run.calibration,
            std::span<const double>(samples.glove.channels.data(),
                                    static_cast<std::size_t>(samples.glove.channel_count)));
    HandTiming& t = timing_[k];
    t.glove_sample_ns = samples.glove.seq != 0 ? samples.glove.device_time_ns : -1;
    t.tracker_sample_ns = samples.tracker.seq != 0 ? samples.tracker.device_time_ns : -1;
    const auto publish = [&](LatestSample& l, std::int64_t sample_ns) {
        l.device_time_ns.store(sample_ns, std::memory_order_relaxed);
        l.tick_ns.store(in.tick_ns, std::memory_order_relaxed);
    };
    publish(latest_samples_[2 * k], t.glove_sample_ns);
    publish(latest_samples_[2 * k + 1], t.tracker_sample_ns);
    t.raw_world_from_tracker = tracker.raw;
    t.tracker_filtered = tracker.filtered;
    t.glove_stale = run.glove_stale.stale(samples.glove.seq, samples.glove.device_time_ns,
                                          source_->gloveHealth(h).state() == streaming, in.tick_ns);
    t.tracker_stale =
        run.tracker_stale.stale(samples.tracker.seq, samples.tracker.device_time_ns,
                                source_->trackerHealth(h).state() == streaming, in.tick_ns);
    run.glove_is_stale = t.glove_stale;
}

// One tick: place (and filter) each hand's tracker, calibrate its glove, step the model on
// every hand, build and publish the frame, then its events.
void Runtime::tickOnce(const TickInputs& in) {
    last_ = in;
    for (int h = 0; h < hand_count_; ++h)
        measureHand(h, in);
    model::step(
        model_, state_,
        std::span<const model::TickInput>(inputs_.data(), static_cast<std::size_t>(hand_count_)),
        result_);
    if (tick_observer_)
        tick_observer_(result_, in);

    messages::FrameTiming timing;
    timing.seq = ++seq_;
    timing.tick_monotonic_ns = in.tick_ns;
    timing.tick_wall_ns = os::wallNs();
    timing.glove_sample_ns = timing_[0].glove_sample_ns;
    timing.tracker_sample_ns = timing_[0].tracker_sample_ns;
    timing.raw_world_from_tracker = timing_[0].raw_world_from_tracker;
    timing.tracker_filtered = timing_[0].tracker_filtered;
    timing.glove_stale = timing_[0].glove_stale;
    timing.tracker_stale = timing_[0].tracker_stale;
    for (int h = 1; h < hand_count_; ++h) {
        const HandTiming& t = timing_[static_cast<std::size_t>(h)];
        messages::HandTiming& out = timing.other_hands[static_cast<std::size_t>(h - 1)];
        out.glove_sample_ns = t.glove_sample_ns;
        out.tracker_sample_ns = t.tracker_sample_ns;
        out.glove_stale = t.glove_stale;
        out.tracker_stale = t.tracker_stale;
        out.raw_world_from_tracker = t.raw_world_from_tracker;
        out.tracker_filtered = t.tracker_filtered;
    }
    std::shared_ptr<v1::Frame> frame = frames_.acquire();
    messages::buildFrame(model_, result_, timing, *frame);
    if (frame_recorder_) {
        // After a frame the recorder lost, its mirror of the objects is behind: it is given
        // this tick's frame with every object (built again, rare), from which it goes on.
        if (!record_every_object_)
            record_every_object_ = !frame_recorder_->push(frame);
        else {
            std::shared_ptr<v1::Frame> whole = frames_.acquire();
            messages::buildFrame(model_, result_, timing, *whole, messages::FrameObjects::All);
            record_every_object_ = !frame_recorder_->push(std::move(whole));
        }
    }
    if (publishers_.frame)
        publishers_.frame(std::move(frame));

    events_.grasp(result_, seq_, in.tick_ns);
    drainNotices();
    for (int h = 0; h < hand_count_; ++h) {
        const HandRun& run = hands_[static_cast<std::size_t>(h)];
        const HandInputs& samples = in.hands[static_cast<std::size_t>(h)];
        if (!run.glove_link)
            events_.presence(h, v1::DEVICE_ROLE_GLOVE, run.glove_spec, samples.glove.seq,
                             samples.glove.device_time_ns, in.tick_ns);
        if (!run.tracker_link)
            events_.presence(h, v1::DEVICE_ROLE_TRACKER, run.tracker_spec, samples.tracker.seq,
                             samples.tracker.device_time_ns, in.tick_ns);
    }
}

// The drivers' notices, queued by their listeners: rare, so publishing them may allocate.
// Nothing queued costs one atomic load a tick.
void Runtime::drainNotices() {
    DeviceNotice notice;
    while (source_->nextNotice(notice)) {
        const HandRun& run = hands_[static_cast<std::size_t>(notice.hand)];
        events_.device(notice,
                       notice.role == v1::DEVICE_ROLE_GLOVE ? run.glove_spec : run.tracker_spec,
                       source_->gloveHandedness(notice.hand));
    }
    const std::uint64_t drops = source_->noticeDrops();
    if (drops != notice_drops_seen_) {
        log::runtime().warn("device notices: {} lost to a full queue (the status has the "
                            "counters)",
                            drops - notice_drops_seen_);
        notice_drops_seen_ = drops;
    }
}

void Runtime::publishSnapshot(std::int64_t now_ns) {
    LoopSnapshot& s = shown_;
    stats_.close(now_ns, seq_, *source_, last_, s);
    describeResult(result_, s);
    for (int h = 0; h < hand_count_; ++h) {
        const auto k = static_cast<std::size_t>(h);
        s.hands[k].glove.stale_after_ns = hands_[k].glove_stale.staleAfterNs();
        s.hands[k].tracker.stale_after_ns = hands_[k].tracker_stale.staleAfterNs();
    }
    s.record_drops = (input_recorder_ ? input_recorder_->drops() : 0) +
                     (frame_recorder_ ? frame_recorder_->drops() : 0);
    if (input_recorder_) {
        s.input_record_state = static_cast<RecordState>(input_recorder_->sink().state());
        s.input_record_error = input_recorder_->sink().error();
    }
    if (frame_recorder_) {
        s.frame_record_state = static_cast<RecordState>(frame_recorder_->sink().state());
        s.frame_record_error = frame_recorder_->sink().error();
    }
    s.replaying = !source_->live();
    s.finished = finished_.load();
    snapshot_slot_.write(s);
    if (source_->live())
        warnIfLate(s);
}

void Runtime::recordedScene(std::vector<model::Object> objects) {
    applyScene(std::move(objects));
}

void Runtime::recordedParams(const model::Params& params) {
    model_.params = params;
    publishStaticInfo();
}

void Runtime::recordedHand(int hand, const model::HandGeometry& geometry) {
    model_.hands[static_cast<std::size_t>(hand)] = geometry;
    publishStaticInfo();
}

void Runtime::recordedCalibration(int hand, const model::Calibration& calibration) {
    hands_[static_cast<std::size_t>(hand)].calibration = calibration;
}

void Runtime::recordedPlacement(int hand, const TrackerPlacement& placement) {
    hands_[static_cast<std::size_t>(hand)].placement = placement;
}

void Runtime::recordedControl(const v1::Control& control) {
    applyControl(control);
}

} // namespace handd::runtime
