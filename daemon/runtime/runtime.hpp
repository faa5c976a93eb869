// The fixed-rate loop: a tick source in, model step, one Frame out per tick; controls between.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "daemon/queue/bounded_queue.hpp"
#include "daemon/runtime/frame_pool.hpp"
#include "daemon/runtime/latest_slot.hpp"
#include "daemon/runtime/live_source.hpp"
#include "daemon/runtime/loop_snapshot.hpp"
#include "daemon/runtime/loop_stats.hpp"
#include "daemon/runtime/scene_load.hpp"
#include "daemon/runtime/stale_rule.hpp"
#include "daemon/runtime/tick_events.hpp"
#include "daemon/runtime/tick_source.hpp"
#include "daemon/runtime/tracker_placement.hpp"
#include "daemon/runtime/tracker_stage.hpp"
#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"
#include "handd/v1/handd.pb.h"
#include "model/calibration.hpp"
#include "model/model.hpp"
#include "recording/input/input_recording.hpp"

namespace handd::runtime {

class InputRecorder;
class FrameRecorder;
class LiveSource;

struct RuntimeConfig {
    double rate_hz = 1000.0;
    int realtime_priority = 20; // SCHED_FIFO priority of the loop thread; 0: normal scheduling
    // hands[0, hand_count) are the devices' hands, in order (a live runtime sets hand_count
    // from its devices, a replay from its recording).
    model::Model model;
    // Each hand's; none: its glove layout's defaults.
    std::array<std::optional<model::Calibration>, model::kMaxHands> calibrations;
    std::vector<model::Object> scene;
    // Each hand's tracker in the scene; live only: a recording brings its own.
    std::array<TrackerPlacement, model::kMaxHands> tracker_placements;
    std::string scene_source; // file or "sim:SCENARIO", for the recording header
    std::string daemon_version;
    std::string record_input;           // input recording path; empty: none
    std::string record_frames;          // test aid: every frame to this file; empty: none
    std::uint64_t fail_after_ticks = 0; // test aid: the loop throws at this tick; 0: never
};

// Where frames and events go (the server, in the daemon). Called on the loop thread.
struct Publishers {
    std::function<void(std::shared_ptr<const v1::Frame>)> frame;
    std::function<void(const v1::Event&)> event;
    // Events the loop gets encoded (a delimited ServerMessage): the SceneChanged, as large as
    // the scene, whose bytes are made where the scene is prepared.
    std::function<void(wire::SharedBytes)> encoded_event;
};

// Every tick's model result and the samples it used, on the loop thread before its frame is
// published: every hand's, whatever the frame carries (tests read hand 1 here).
using TickObserver = std::function<void(const model::TickResult&, const TickInputs&)>;

// One hand's state on the loop thread: its calibration, tracker stage and stale rules.
struct HandRun {
    model::Calibration calibration;
    TrackerPlacement placement;
    TrackerStage tracker;
    StaleRule glove_stale;
    StaleRule tracker_stale;
    bool glove_is_stale = true; // at the latest tick
    // Fixed at construction: the specs as the status names them, and which devices have a
    // link of their own (their driver reports its state; the others get the sample-age rule).
    std::string glove_spec;
    std::string tracker_spec;
    bool glove_link = false;
    bool tracker_link = false;
};

// What one hand's devices were at a tick: what a frame says of each hand's device timing
// (hand 0's in messages::FrameTiming's own fields, hand h's in its other_hands[h - 1]).
struct HandTiming {
    std::int64_t glove_sample_ns = -1;
    std::int64_t tracker_sample_ns = -1;
    bool glove_stale = true;
    bool tracker_stale = true;
    model::Pose raw_world_from_tracker;
    bool tracker_filtered = false;
};

// Threads: each device has its own (the driver's); the loop has one; the server calls
// welcome() and control() from its threads. The loop never locks, never waits on a device
// or a client: devices hand over through LatestSlots (LiveSource), controls arrive through a
// lock-free bounded queue and are applied between ticks, answered through a promise.
class Runtime final : private RecordedSteps {
public:
    // Live: the loop ticks on the wall clock from the devices' latest samples.
    Runtime(RuntimeConfig config, std::unique_ptr<drivers::GloveDriver> glove,
            std::unique_ptr<drivers::TrackerDriver> tracker);
    // Live, several hands: hands[h] drives the model's hand h (config.model.hands[h]).
    Runtime(RuntimeConfig config, std::vector<HandDevices> hands);
    // Replay: the loop runs the recorded ticks, in order, on the recorded samples (paced at
    // the loop rate); the scene and parameters come from the recording.
    Runtime(RuntimeConfig config, recording::InputRecording recording);
    ~Runtime() override;

    void setPublishers(Publishers publishers); // before start()
    void setTickObserver(TickObserver observer) { tick_observer_ = std::move(observer); } // too
    // Throws std::runtime_error when the recorder cannot start or a device fails to.
    void start();
    void stop(); // joins the loop and the devices; flushes recorders; idempotent

    // Any thread (readers are serialised among themselves; the loop never waits for them).
    LoopSnapshot snapshot();
    // Advances once per loop iteration: a watchdog that sees it stand still knows the loop
    // is stuck (in the model, a control, a publisher), not merely slow to report.
    std::uint64_t heartbeat() const { return heartbeat_.load(std::memory_order_relaxed); }
    bool finished(); // replay done, or the loop failed
    // Why the loop stopped on an exception (empty while it has not): the daemon then exits 1.
    std::string failure();
    // After stop(): why a recording is incomplete for its file's sake (a write failed, or the
    // stop gave up on records); empty when none is. The daemon then exits 1.
    std::string recordingProblem() const;
    // For the end of a replay: " (the recording is truncated: ...)", or empty.
    std::string replayEndNote() const;

    // Any thread: what a new client is told, and an authorised command (applied between
    // ticks; status requests answered at once).
    v1::Welcome welcome();
    // `received_ns` (monotonic): when the command arrived, 0 for now. The scene-load limit
    // counts loads by their arrival, so that how long each took to answer (a slow host, a
    // queue behind a big scene) neither lets more through nor refuses fewer.
    v1::ControlReply control(const v1::Control& control, std::int64_t received_ns = 0);
    // Any thread: a Status of the devices alone, what the status line prints each second; the
    // full one (control()'s) copies the scene too, 16,384 objects at most.
    v1::Status deviceStatus();
    // Any thread: a reload's controls (parameters, a scene), applied in one go between two
    // ticks, every one or none: a refusal of any leaves everything as it was. Scene loads here
    // are the operator's, not a client's: not rate-limited.
    v1::ControlReply controlAll(const std::vector<v1::Control>& controls);
    // Any thread: a new geometry of hand `hand` (the glove's side, daemon/app/hand_side.hpp),
    // applied between ticks like a control and recorded like one; new clients' Welcome has it.
    v1::ControlReply replaceHand(int hand, const model::HandGeometry& geometry);
    v1::ControlReply replaceHand(const model::HandGeometry& geometry) {
        return replaceHand(0, geometry);
    }
    // Any thread: a hand's geometry in force (as new clients' Welcome shows it).
    model::HandGeometry hand(int hand = 0);
    int handCount() const { return hand_count_; }
    // Any thread: a glove's side as it reports it (Unknown until it has, or if it cannot).
    drivers::Handedness gloveHandedness(int hand = 0) const {
        return source_->gloveHandedness(hand);
    }

    // How long control() waits for the loop before answering "timed out".
    static constexpr std::chrono::milliseconds kControlTimeout{2000};

private:
    struct ControlRequest {
        v1::Control control;
        std::optional<model::HandGeometry> hand; // replaceHand() instead of a v1 control
        int hand_index = 0;                      // its hand
        std::optional<PreparedScene> scene;      // a LoadScene, prepared by control()
        bool all_or_none = false;                // controlAll(): `batch` and `scene` at once
        std::vector<v1::Control> batch;          // its set_parameters
        std::string recorded; // the control serialised for the input recording, if one runs
        std::vector<std::string> recorded_batch; // batch's, likewise
        std::promise<v1::ControlReply> reply;
    };
    struct StaticInfo {
        model::Model model;
        std::shared_ptr<const std::vector<model::Object>> scene;
    };

    Runtime(RuntimeConfig config, std::unique_ptr<TickSource> source);
    void loop();
    void runLoop();
    void warnIfLate(const LoopSnapshot& s);
    void tickOnce(const TickInputs& in);
    void measureHand(int hand, const TickInputs& in);
    void applyPendingControls();
    v1::ControlReply applyControl(const v1::Control& control);
    v1::ControlReply applyCalibrate(const v1::Control& control);
    v1::ControlReply applyBatch(ControlRequest& request);
    void applyScene(std::vector<model::Object> objects);
    void installScene(PreparedScene& scene);
    // `scene`: the objects as new clients are told them; none: a copy of the current ones.
    void publishStaticInfo(std::shared_ptr<const std::vector<model::Object>> scene = nullptr);
    std::optional<v1::ControlReply> prepareLoad(const v1::Control& control, ControlRequest& request,
                                                std::int64_t received_ns);
    std::optional<v1::ControlReply> takeScene(const v1::Control& control, ControlRequest& request);
    void publishSnapshot(std::int64_t now_ns);
    void startRecorders();
    void startInputRecorder();
    void drainNotices();
    v1::ControlReply submit(std::shared_ptr<ControlRequest> request);
    v1::Status status();
    std::vector<v1::DeviceStatus> devices(const LoopSnapshot& s) const;
    int calibrateHand(const v1::Control& control) const;
    // A hand's geometry in force, into the input recording (recordHand), or as its record.
    void recordHand(int hand);
    std::pair<recording::RecordType, std::string> handRecord(int hand) const;

    // RecordedSteps: what a replayed recording applies between its ticks.
    void recordedScene(std::vector<model::Object> objects) override;
    void recordedParams(const model::Params& params) override;
    void recordedHand(int hand, const model::HandGeometry& geometry) override;
    void recordedCalibration(int hand, const model::Calibration& calibration) override;
    void recordedPlacement(int hand, const TrackerPlacement& placement) override;
    void recordedControl(const v1::Control& control) override;

    RuntimeConfig config_;
    std::unique_ptr<TickSource> source_;
    LiveSource* live_ = nullptr; // source_, when it is the live devices
    Publishers publishers_;
    TickObserver tick_observer_;
    const int hand_count_; // the source's hands, the model's hand_count

    // Loop-thread state.
    model::Model model_;
    std::array<HandRun, model::kMaxHands> hands_;
    std::array<model::TickInput, model::kMaxHands> inputs_{};
    std::array<HandTiming, model::kMaxHands> timing_{};
    model::State state_;
    model::TickResult result_;
    TickInputs last_; // the inputs of the latest tick
    FramePool frames_;
    LoopStats stats_;
    TickEvents events_;
    std::uint64_t notice_drops_seen_ = 0;
    std::uint64_t seq_ = 0;
    LoopSnapshot shown_;

    // Hand-over between threads.
    // Each device's latest sample as of the latest tick, [2h] hand h's glove and [2h + 1] its
    // tracker: the status's sample age between the loop's snapshots, which are a second apart
    // (a device lost for most of a second must not look 70 ms old). Stored by the loop each
    // tick, relaxed: a status needs each figure whole, not both of one tick.
    struct LatestSample {
        std::atomic<std::int64_t> device_time_ns{-1}; // -1: no sample yet
        std::atomic<std::int64_t> tick_ns{0};
    };
    std::array<LatestSample, 2 * model::kMaxHands> latest_samples_{};
    LatestSlot<LoopSnapshot> snapshot_slot_;
    std::mutex snapshot_readers_; // readers only; the loop writes lock-free
    LoopSnapshot snapshot_last_;
    queue::BoundedQueue<std::shared_ptr<ControlRequest>> controls_{64};
    // control()'s callers (the server's io threads, the main thread) share the scene limit.
    std::mutex scene_limit_mutex_;
    SceneLoadLimit scene_limit_{kSceneLoadsPerSecond, kSceneLoadBurst};
    std::atomic<std::uint64_t> scene_loads_limited_{0};
    // Welcome/status data; the loop swaps it in only after a control changed it.
    std::mutex static_mutex_;
    std::shared_ptr<const StaticInfo> static_info_;

    std::unique_ptr<InputRecorder> input_recorder_;
    std::unique_ptr<FrameRecorder> frame_recorder_;
    // The recorder lost a frame (or has none yet): its next one lists every object.
    bool record_every_object_ = true;
    std::atomic<bool> running_{false};
    std::atomic<bool> finished_{false};
    std::atomic<bool> stopping_{false}; // stop() was called: controls are refused from then on
    std::atomic<std::uint64_t> heartbeat_{0}; // written by the loop thread only
    std::mutex failure_mutex_;
    std::string failure_;
    std::uint64_t late_missed_ = 0;   // missed ticks at the last lateness check
    std::int64_t late_warned_ns_ = 0; // when the loop last said it runs late
    std::thread thread_;
};

// The model layout a driver names (model::layoutName); nullopt when unknown.
std::optional<model::GloveLayout> layoutFromName(std::string_view name);

} // namespace handd::runtime
