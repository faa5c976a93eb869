// The fixed-rate loop: a tick source in, model step, one Frame out per tick; controls between.
#pragma once

#include <atomic>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/queue/bounded_queue.hpp"
#include "daemon/runtime/frame_pool.hpp"
#include "daemon/runtime/latest_slot.hpp"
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
    model::Model model;
    std::optional<model::Calibration> calibration; // none: the glove layout's defaults
    std::vector<model::Object> scene;
    TrackerPlacement tracker_placement; // live only: a recording brings its own
    std::string scene_source;           // file or "sim:SCENARIO", for the recording header
    std::string daemon_version;
    std::string record_input;           // input recording path; empty: none
    std::string record_frames;          // test aid: every frame to this file; empty: none
    std::uint64_t fail_after_ticks = 0; // test aid: the loop throws at this tick; 0: never
};

// Where frames and events go (the server, in the daemon). Called on the loop thread.
struct Publishers {
    std::function<void(std::shared_ptr<const v1::Frame>)> frame;
    std::function<void(const v1::Event&)> event;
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
    // Replay: the loop runs the recorded ticks, in order, on the recorded samples (paced at
    // the loop rate); the scene and parameters come from the recording.
    Runtime(RuntimeConfig config, recording::InputRecording recording);
    ~Runtime() override;

    void setPublishers(Publishers publishers); // before start()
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
    // Any thread: a reload's controls (parameters, a scene), applied in one go between two
    // ticks, every one or none: a refusal of any leaves everything as it was. Scene loads here
    // are the operator's, not a client's: not rate-limited.
    v1::ControlReply controlAll(const std::vector<v1::Control>& controls);
    // Any thread: a new hand geometry (the glove's side, daemon/app/hand_side.hpp), applied
    // between ticks like a control and recorded like one; new clients' Welcome has it.
    v1::ControlReply replaceHand(const model::HandGeometry& hand);
    // Any thread: the hand geometry in force (as new clients' Welcome shows it).
    model::HandGeometry hand();
    // Any thread: the glove's side as it reports it (Unknown until it has, or if it cannot).
    drivers::Handedness gloveHandedness() const { return source_->gloveHandedness(); }

    // How long control() waits for the loop before answering "timed out".
    static constexpr std::chrono::milliseconds kControlTimeout{2000};

private:
    struct ControlRequest {
        v1::Control control;
        std::optional<model::HandGeometry> hand; // replaceHand() instead of a v1 control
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

    // RecordedSteps: what a replayed recording applies between its ticks.
    void recordedScene(std::vector<model::Object> objects) override;
    void recordedParams(const model::Params& params) override;
    void recordedHand(const model::HandGeometry& hand) override;
    void recordedCalibration(const model::Calibration& calibration) override;
    void recordedPlacement(const TrackerPlacement& placement) override;
    void recordedControl(const v1::Control& control) override;

    RuntimeConfig config_;
    std::unique_ptr<TickSource> source_;
    LiveSource* live_ = nullptr; // source_, when it is the live devices
    Publishers publishers_;
    // Fixed at construction: the specs as the status names them, and which devices have a
    // link of their own (their driver reports its state; the others get the sample-age rule).
    std::string glove_spec_;
    std::string tracker_spec_;
    bool glove_link_ = false;
    bool tracker_link_ = false;

    // Loop-thread state.
    model::Model model_;
    model::Calibration calibration_;
    model::State state_;
    model::TickResult result_;
    TickInputs last_; // the inputs of the latest tick
    FramePool frames_;
    LoopStats stats_;
    TickEvents events_;
    TrackerPlacement placement_;
    TrackerStage tracker_;
    StaleRule glove_stale_;
    StaleRule tracker_stale_;
    bool glove_is_stale_ = true; // at the latest tick
    std::uint64_t notice_drops_seen_ = 0;
    std::uint64_t seq_ = 0;
    LoopSnapshot shown_;

    // Hand-over between threads.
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
