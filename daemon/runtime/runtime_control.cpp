// The Runtime's control side: requests queued from server threads, applied between ticks.
#include <algorithm>
#include <future>

#include "config/parameters.hpp"
#include "daemon/log/log.hpp"
#include "daemon/runtime/calibration_poses.hpp"
#include "daemon/runtime/device_status.hpp"
#include "daemon/runtime/input_recorder.hpp"
#include "daemon/runtime/live_source.hpp"
#include "daemon/runtime/model_record.hpp"
#include "daemon/runtime/runtime.hpp"
#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "model/bounds.hpp"
#include "os/clock.hpp"

namespace handd::runtime {

using os::monotonicNs;
using os::wallNs;

namespace {

v1::ControlReply refuse(const v1::Control& control, std::string message) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    reply.set_ok(false);
    reply.set_message(std::move(message));
    return reply;
}

} // namespace

// Loop thread, or the constructor before the loop exists: a scene prepared here (a replay's
// recorded scenes, the constructor's); a client's is prepared off the loop (prepareLoad).
void Runtime::applyScene(std::vector<model::Object> objects) {
    PreparedScene scene = prepareScene(std::move(objects), hand_count_);
    installScene(scene);
}

// The whole state is replaced, memories and paths with it, as a new scene asks. `scene` then
// holds the old state, which its owner frees, off the loop when the request came from a
// client. Every way the scene changes comes here (a load_scene control from a client, a
// reload or a scenario starting over; a replay's recorded scene or control), so this is
// where clients are told, before the next tick's frame, the first with the new objects. The
// constructor's scene, before any publisher, is the one the Welcome has.
void Runtime::installScene(PreparedScene& scene) {
    std::swap(state_, scene.state);
    std::swap(result_, scene.result);
    events_.resetObjects(state_.objects.size());
    publishStaticInfo(scene.objects);
    // A replay's frames carry the recording's clock: the event the same one, its latest tick.
    events_.sceneChanged(*scene.scene_bytes, seq_ + 1,
                         source_->live() ? monotonicNs() : last_.tick_ns);
}

void Runtime::publishStaticInfo(std::shared_ptr<const std::vector<model::Object>> scene) {
    if (!scene)
        scene = std::make_shared<const std::vector<model::Object>>(state_.objects);
    auto info = std::make_shared<StaticInfo>(StaticInfo{model_, std::move(scene)});
    std::lock_guard lock(static_mutex_);
    static_info_ = std::move(info);
}

void Runtime::applyPendingControls() {
    while (auto request = controls_.tryPop()) {
        if ((*request)->all_or_none) {
            (*request)->reply.set_value(applyBatch(**request));
            continue;
        }
        if ((*request)->scene) {
            installScene(*(*request)->scene);
            if (input_recorder_)
                input_recorder_->blob(recording::RecordType::Control,
                                      std::move((*request)->recorded));
            v1::ControlReply reply;
            reply.set_request_id((*request)->control.request_id());
            reply.set_ok(true);
            reply.set_message("scene loaded: " + std::to_string(state_.objects.size()) +
                              " objects");
            (*request)->reply.set_value(std::move(reply));
            continue;
        }
        if ((*request)->hand) {
            recordedHand((*request)->hand_index, *(*request)->hand);
            if (input_recorder_)
                recordHand((*request)->hand_index);
            v1::ControlReply reply;
            reply.set_ok(true);
            reply.set_message("hand replaced");
            (*request)->reply.set_value(std::move(reply));
            continue;
        }
        v1::ControlReply reply = applyControl((*request)->control);
        if (reply.ok() && input_recorder_)
            input_recorder_->blob(recording::RecordType::Control, std::move((*request)->recorded));
        (*request)->reply.set_value(std::move(reply));
    }
}

v1::ControlReply Runtime::applyControl(const v1::Control& control) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    switch (control.command_case()) {
    case v1::Control::kLoadScene: {
        // A replayed recording's loads; a client's are prepared by control() off the loop.
        std::string error;
        auto scene = prepareScene(control.load_scene(), error, hand_count_);
        if (!scene)
            return refuse(control, error);
        installScene(*scene);
        reply.set_message("scene loaded: " + std::to_string(state_.objects.size()) + " objects");
        break;
    }
    case v1::Control::kSetParameter: {
        const auto& set = control.set_parameter();
        const std::string error = config::applyParameter(set, model_.params, state_.objects);
        if (!error.empty())
            return refuse(control, error);
        publishStaticInfo();
        reply.set_message(v1::Parameter_Name(set.parameter()) + " set");
        break;
    }
    case v1::Control::kResetContacts:
        model::resetContacts(state_);
        reply.set_message("contacts reset");
        break;
    case v1::Control::kCalibrate:
        return applyCalibrate(control);
    default:
        return refuse(control, "unknown command");
    }
    reply.set_ok(true);
    return reply;
}

namespace {

std::optional<CalibrationPose> poseFromProto(v1::CalibrationPose pose) {
    switch (pose) {
    case v1::CALIBRATION_POSE_FLAT:
        return CalibrationPose::Flat;
    case v1::CALIBRATION_POSE_FIST:
        return CalibrationPose::Fist;
    case v1::CALIBRATION_POSE_THUMB_OUT:
        return CalibrationPose::ThumbOut;
    default:
        return std::nullopt;
    }
}

} // namespace

// The hand a Calibrate names (absent: 0); a value not below handCount() is refused by
// applyCalibrate.
int Runtime::calibrateHand(const v1::Control& control) const {
    return static_cast<int>(std::min<std::uint32_t>(control.calibrate().hand(), 1000));
}

// A pose is taken from the glove sample of the latest tick, which must be fresh: a
// calibration from a lost glove's last reading would be the wrong hand's.
v1::ControlReply Runtime::applyCalibrate(const v1::Control& control) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    const int h = calibrateHand(control);
    if (h < 0 || h >= hand_count_)
        return refuse(control, "calibrate: no hand " + std::to_string(h) + " (the daemon has " +
                                   std::to_string(hand_count_) + ")");
    HandRun& run = hands_[static_cast<std::size_t>(h)];
    // With two hands, each reply says whose glove it calibrated.
    const std::string whose = hand_count_ > 1 ? "hand " + std::to_string(h) + ": " : "";
    model::Calibration& calibration = run.calibration;
    const drivers::GloveSample& glove = last_.hands[static_cast<std::size_t>(h)].glove;
    const v1::CalibrationPose asked = control.calibrate().pose();
    if (asked == v1::CALIBRATION_POSE_DEFAULTS) {
        calibration = model::Calibration::defaults(calibration.layout);
        reply.set_message(whose + "calibration: layout defaults");
    } else {
        const auto pose = poseFromProto(asked);
        if (!pose)
            return refuse(control, "calibrate: unknown pose (flat, fist, thumb out, defaults)");
        if (glove.seq == 0)
            return refuse(control, whose + "calibrate: no glove sample yet");
        if (run.glove_is_stale)
            return refuse(control, whose + "calibrate: the glove's sample is stale (" +
                                       drivers::stateName(source_->gloveHealth(h).state()) +
                                       "): hold the pose again once the glove streams");
        const PoseOutcome outcome =
            applyPose(calibration, *pose,
                      std::span<const double>(glove.channels.data(),
                                              static_cast<std::size_t>(glove.channel_count)));
        if (!outcome.ok)
            return refuse(control, whose + outcome.message);
        reply.set_message(whose + outcome.message);
        for (int i = 0; i < glove.channel_count; ++i)
            reply.mutable_calibration()->add_reading(glove.channels[static_cast<std::size_t>(i)]);
    }
    messages::toProto(calibration, *reply.mutable_calibration());
    reply.set_ok(true);
    return reply;
}

model::HandGeometry Runtime::hand(int hand) {
    std::lock_guard lock(static_mutex_);
    return static_info_->model.hands[static_cast<std::size_t>(hand)];
}

v1::Welcome Runtime::welcome() {
    std::shared_ptr<const StaticInfo> info;
    {
        std::lock_guard lock(static_mutex_);
        info = static_info_;
    }
    messages::WelcomeInfo w;
    w.daemon_version = config_.daemon_version;
    w.tick_rate_hz = config_.rate_hz;
    w.monotonic_ns = monotonicNs();
    w.wall_ns = wallNs();
    w.devices = devices(snapshot());
    return messages::buildWelcome(info->model, *info->scene, w);
}

// Rates from the latest snapshot (samples a second over its window); the sample counts as the
// sources count them now, and the latest sample's age as of now, from what the loop stored at
// its latest tick; states,
// counters and errors straight from the drivers (atomics, and a mutex of the driver's that
// the loop never takes). Each hand's glove then tracker, hand 0 first: with one hand the two
// devices of before, each with its hand index.
std::vector<v1::DeviceStatus> Runtime::devices(const LoopSnapshot& s) const {
    std::vector<v1::DeviceStatus> out(static_cast<std::size_t>(2 * hand_count_));
    // A replay's clock is its recording's: its age is the one at the latest tick.
    const bool live = source_->live();
    const std::int64_t now_ns = monotonicNs();
    const auto age = [&](std::size_t i) -> std::int64_t {
        const LatestSample& l = latest_samples_[i];
        const std::int64_t t = l.device_time_ns.load(std::memory_order_relaxed);
        const std::int64_t at = live ? now_ns : l.tick_ns.load(std::memory_order_relaxed);
        return t < 0 ? -1 : std::max<std::int64_t>(0, at - t);
    };
    for (int h = 0; h < hand_count_; ++h) {
        const auto k = static_cast<std::size_t>(h);
        const HandRun& run = hands_[k];
        const HandDeviceFigures& f = s.hands[k];
        const DeviceFigures glove = source_->glove(h);
        const DeviceFigures tracker = source_->tracker(h);
        const DeviceView g{v1::DEVICE_ROLE_GLOVE,
                           glove.spec,
                           &source_->gloveHealth(h),
                           run.glove_link,
                           glove.samples,
                           f.glove.rate_hz,
                           age(2 * k),
                           f.glove.stale_after_ns,
                           source_->gloveHandedness(h)};
        const DeviceView t{v1::DEVICE_ROLE_TRACKER,
                           tracker.spec,
                           &source_->trackerHealth(h),
                           run.tracker_link,
                           tracker.samples,
                           f.tracker.rate_hz,
                           age(2 * k + 1),
                           f.tracker.stale_after_ns};
        fillDeviceStatus(g, out[2 * k]);
        fillDeviceStatus(t, out[2 * k + 1]);
        out[2 * k].set_hand(static_cast<std::uint32_t>(h));
        out[2 * k + 1].set_hand(static_cast<std::uint32_t>(h));
    }
    return out;
}

v1::Status Runtime::deviceStatus() {
    v1::Status status;
    for (auto& d : devices(snapshot()))
        *status.add_devices() = std::move(d);
    return status;
}

v1::Status Runtime::status() {
    std::shared_ptr<const StaticInfo> info;
    {
        std::lock_guard lock(static_mutex_);
        info = static_info_;
    }
    const LoopSnapshot s = snapshot();
    v1::Status status;
    status.set_daemon_version(config_.daemon_version);
    for (auto& d : devices(s))
        *status.add_devices() = std::move(d);
    auto* loop = status.mutable_loop();
    loop->set_tick_rate_hz(config_.rate_hz);
    loop->set_measured_rate_hz(s.measured_rate_hz);
    loop->set_jitter_mean_us(s.jitter_mean_ns * 1e-3);
    loop->set_jitter_max_us(static_cast<double>(s.jitter_max_ns) * 1e-3);
    loop->set_jitter_p99_us(static_cast<double>(s.jitter_p99_ns) * 1e-3);
    loop->set_ticks(s.ticks);
    loop->set_overruns(s.missed);
    messages::toProto(info->model.params, *status.mutable_params());
    for (const auto& object : *info->scene)
        messages::toProto(object, *status.mutable_scene()->add_objects());
    return status;
}

v1::ControlReply Runtime::control(const v1::Control& control, std::int64_t received_ns) {
    if (control.command_case() == v1::Control::kStatus) {
        v1::ControlReply reply;
        reply.set_request_id(control.request_id());
        reply.set_ok(true);
        *reply.mutable_status() = status();
        return reply;
    }
    // Replaying must see only the recorded commands, or it would not reproduce the run.
    if (!source_->live())
        return refuse(control, "replaying a recording: only status requests are accepted");
    auto request = std::make_shared<ControlRequest>();
    if (control.command_case() == v1::Control::kLoadScene) {
        // The loop takes the scene prepared and reads only the request's id: the objects (up
        // to 16,384) are not copied.
        request->control.set_request_id(control.request_id());
        if (auto refused = prepareLoad(control, *request, received_ns))
            return *refused;
    } else {
        request->control = control;
        if (input_recorder_)
            request->recorded = control.SerializeAsString();
    }
    v1::ControlReply reply = submit(request);
    // The old scene's state came back in the request: freed here, on the caller's thread.
    request.reset();
    if (reply.ok())
        *reply.mutable_status() = status();
    return reply;
}

// Loop thread: the batch's parameters on copies first, so that a refusal changes nothing;
// then all of them, and the scene, at once.
v1::ControlReply Runtime::applyBatch(ControlRequest& request) {
    model::Params params = model_.params;
    std::vector<model::Object> objects = state_.objects; // a reload: it may allocate
    for (const auto& control : request.batch) {
        const std::string error = config::applyParameter(control.set_parameter(), params, objects);
        if (!error.empty())
            return refuse(request.control, error + " (nothing of the reload applied)");
    }
    model_.params = params;
    for (std::size_t i = 0; i < objects.size(); ++i)
        state_.objects[i].mu_max = objects[i].mu_max;
    if (input_recorder_)
        for (auto& bytes : request.recorded_batch)
            input_recorder_->blob(recording::RecordType::Control, std::move(bytes));
    if (request.scene) {
        installScene(*request.scene);
        if (input_recorder_)
            input_recorder_->blob(recording::RecordType::Control, std::move(request.recorded));
    } else {
        publishStaticInfo();
    }
    v1::ControlReply reply;
    reply.set_ok(true);
    reply.set_message(std::to_string(request.batch.size()) + " parameters" +
                      (request.scene
                           ? ", a scene of " + std::to_string(state_.objects.size()) + " objects"
                           : std::string()) +
                      " applied");
    return reply;
}

v1::ControlReply Runtime::controlAll(const std::vector<v1::Control>& controls) {
    if (!source_->live())
        return refuse(v1::Control{}, "replaying a recording: the recording's settings are used");
    auto request = std::make_shared<ControlRequest>();
    request->all_or_none = true;
    for (const auto& control : controls) {
        if (control.has_load_scene()) {
            if (auto refused = takeScene(control, *request))
                return *refused;
        } else if (control.has_set_parameter()) {
            request->batch.push_back(control);
            if (input_recorder_)
                request->recorded_batch.push_back(control.SerializeAsString());
        } else {
            return refuse(control, "a reload sends parameters and a scene only");
        }
    }
    if (request->batch.empty() && !request->scene) {
        v1::ControlReply nothing;
        nothing.set_ok(true);
        return nothing;
    }
    v1::ControlReply reply = submit(request);
    request.reset(); // the old scene's state, freed here
    return reply;
}

// Caller's thread: the limit, then the parse, the checks and the new state, so that the loop
// only swaps it in. nullopt: the request is ready to submit.
std::optional<v1::ControlReply> Runtime::prepareLoad(const v1::Control& control,
                                                     ControlRequest& request,
                                                     std::int64_t received_ns) {
    std::int64_t retry_after_ns = 0;
    bool allowed = false;
    const std::int64_t now_ns = monotonicNs();
    if (received_ns <= 0 || received_ns > now_ns)
        received_ns = now_ns;
    {
        std::lock_guard lock(scene_limit_mutex_);
        allowed = scene_limit_.tryTake(received_ns, retry_after_ns);
    }
    if (!allowed) {
        // The bucket was read at the arrival; a retry is owed from now.
        retry_after_ns = std::max<std::int64_t>(retry_after_ns - (now_ns - received_ns), 1'000'000);
        const std::uint64_t n = scene_loads_limited_.fetch_add(1) + 1;
        log::runtime().warn("scene load refused: more than {:g} a second ({} refused so far)",
                            kSceneLoadsPerSecond, n);
        const auto retry_ms = static_cast<std::uint32_t>((retry_after_ns + 999'999) / 1'000'000);
        v1::ControlReply reply =
            refuse(control, "scene loads are limited to " +
                                std::to_string(static_cast<int>(kSceneLoadsPerSecond)) +
                                " a second: retry in " + std::to_string(retry_ms) + " ms");
        reply.set_retry_after_ms(retry_ms);
        return reply;
    }
    return takeScene(control, request);
}

// Caller's thread: a LoadScene parsed, checked and built into `request` (and its bytes kept
// for the input recording), for a client's load and a reload's alike. nullopt: ready.
std::optional<v1::ControlReply> Runtime::takeScene(const v1::Control& control,
                                                   ControlRequest& request) {
    std::string error;
    request.scene = prepareScene(control.load_scene(), error, hand_count_);
    if (!request.scene)
        return refuse(control, error);
    if (input_recorder_)
        request.recorded = control.SerializeAsString();
    return std::nullopt;
}

v1::ControlReply Runtime::replaceHand(int hand, const model::HandGeometry& geometry) {
    if (!source_->live())
        return refuse(v1::Control{}, "replaying a recording: the recording's hand is used");
    if (hand < 0 || hand >= hand_count_)
        return refuse(v1::Control{}, "no hand " + std::to_string(hand));
    auto request = std::make_shared<ControlRequest>();
    request->hand = geometry;
    request->hand_index = hand;
    return submit(std::move(request));
}

v1::ControlReply Runtime::submit(std::shared_ptr<ControlRequest> request) {
    // Before start() a request waits for the loop's first tick: the daemon accepts clients a
    // moment before its loop starts, and a control sent then is no error of the client's. Once
    // the loop has ended or been stopped nothing would apply it.
    if (!running_.load() && (finished_.load() || stopping_.load()))
        return refuse(request->control, "the loop is not running");
    auto future = request->reply.get_future();
    if (!controls_.tryPush(request))
        return refuse(request->control, "busy: too many control requests queued");
    if (future.wait_for(kControlTimeout) != std::future_status::ready)
        return refuse(request->control, "timed out waiting for the loop");
    return future.get();
}

} // namespace handd::runtime
