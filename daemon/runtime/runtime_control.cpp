// The Runtime's control side: requests queued from server threads, applied between ticks.
#include <future>
#include <set>

#include "config/parameters.hpp"
#include "daemon/log/log.hpp"
#include "daemon/protocol/bounds.hpp"
#include "daemon/protocol/convert.hpp"
#include "daemon/protocol/frame_builder.hpp"
#include "daemon/runtime/input_recorder.hpp"
#include "daemon/runtime/live_source.hpp"
#include "daemon/runtime/runtime.hpp"
#include "wire/clock/clock.hpp"

namespace handd::runtime {

using wire::monotonicNs;
using wire::wallNs;

namespace {

v1::ControlReply refuse(const v1::Control& control, std::string message) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    reply.set_ok(false);
    reply.set_message(std::move(message));
    return reply;
}

} // namespace

// Loop thread, or the constructor before the loop exists. Resizing state is fine here:
// it happens between ticks.
void Runtime::applyScene(std::vector<model::Object> objects) {
    state_ = model::makeState(model_, std::move(objects));
    result_ = model::makeResult(state_);
    events_.resetObjects(state_.objects.size());
    publishStaticInfo();
}

void Runtime::publishStaticInfo() {
    auto info = std::make_shared<StaticInfo>(StaticInfo{model_, state_.objects});
    std::lock_guard lock(static_mutex_);
    static_info_ = std::move(info);
}

void Runtime::applyPendingControls() {
    while (auto request = controls_.tryPop()) {
        v1::ControlReply reply = applyControl((*request)->control);
        if (reply.ok() && input_recorder_)
            input_recorder_->blob(drivers::replay::RecordType::Control,
                                  (*request)->control.SerializeAsString());
        (*request)->reply.set_value(std::move(reply));
    }
}

v1::ControlReply Runtime::applyControl(const v1::Control& control) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    switch (control.command_case()) {
    case v1::Control::kLoadScene: {
        std::vector<model::Object> objects;
        std::set<int> ids;
        if (control.load_scene().objects_size() > protocol::bounds::kMaxSceneObjects)
            return refuse(control, "scene has more than " +
                                       std::to_string(protocol::bounds::kMaxSceneObjects) +
                                       " objects");
        for (int i = 0; i < control.load_scene().objects_size(); ++i) {
            std::string error;
            auto object = protocol::objectFromProto(control.load_scene().objects(i), error);
            if (!object)
                return refuse(control, "objects[" + std::to_string(i) + "]: " + error);
            if (!ids.insert(object->id).second)
                return refuse(control, "objects[" + std::to_string(i) + "].id: " +
                                           std::to_string(object->id) + " is used twice");
            objects.push_back(*object);
        }
        applyScene(std::move(objects));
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

v1::ControlReply Runtime::applyCalibrate(const v1::Control& control) {
    v1::ControlReply reply;
    reply.set_request_id(control.request_id());
    const drivers::GloveSample& glove = last_.glove;
    switch (control.calibrate().pose()) {
    case v1::CALIBRATION_POSE_DEFAULTS:
        calibration_ = model::Calibration::defaults(calibration_.layout);
        reply.set_message("calibration: layout defaults");
        break;
    case v1::CALIBRATION_POSE_FLAT:
        // Flat hand = every joint at 0: move each channel's offset so this reading maps
        // there, keeping the gains.
        if (glove.seq == 0)
            return refuse(control, "calibrate: no glove sample yet");
        for (int i = 0; i < glove.channel_count; ++i) {
            const auto k = static_cast<std::size_t>(i);
            calibration_.offset[k] = -calibration_.gain[k] * glove.channels[k];
        }
        reply.set_message("calibration: offsets from a flat hand");
        break;
    default:
        return refuse(control, "calibrate: this pose is not supported yet");
    }
    reply.set_ok(true);
    return reply;
}

v1::Welcome Runtime::welcome() {
    std::shared_ptr<const StaticInfo> info;
    {
        std::lock_guard lock(static_mutex_);
        info = static_info_;
    }
    protocol::WelcomeInfo w;
    w.daemon_version = config_.daemon_version;
    w.tick_rate_hz = config_.rate_hz;
    w.monotonic_ns = monotonicNs();
    w.wall_ns = wallNs();
    return protocol::buildWelcome(info->model, info->scene, w);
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
    // Counts, rates and ages all from the same snapshot, so they agree with each other.
    auto device = [&](v1::DeviceRole role, const std::string& spec, std::uint64_t samples,
                      double rate_hz, std::int64_t age_ns) {
        auto* d = status.add_devices();
        d->set_role(role);
        d->set_spec(spec);
        d->set_connected(samples > 0 && age_ns >= 0 && age_ns < kDeviceLostNs);
        d->set_samples(samples);
        d->set_sample_rate_hz(rate_hz);
        d->set_last_sample_age_ns(age_ns);
    };
    device(v1::DEVICE_ROLE_GLOVE, source_->glove().spec, s.glove_samples, s.glove_rate_hz,
           s.glove_age_ns);
    device(v1::DEVICE_ROLE_TRACKER, source_->tracker().spec, s.tracker_samples, s.tracker_rate_hz,
           s.tracker_age_ns);
    auto* loop = status.mutable_loop();
    loop->set_tick_rate_hz(config_.rate_hz);
    loop->set_measured_rate_hz(s.measured_rate_hz);
    loop->set_jitter_mean_us(s.jitter_mean_ns * 1e-3);
    loop->set_jitter_max_us(static_cast<double>(s.jitter_max_ns) * 1e-3);
    loop->set_jitter_p99_us(static_cast<double>(s.jitter_p99_ns) * 1e-3);
    loop->set_ticks(s.ticks);
    loop->set_overruns(s.missed);
    protocol::toProto(info->model.params, *status.mutable_params());
    for (const auto& object : info->scene)
        protocol::toProto(object, *status.mutable_scene()->add_objects());
    return status;
}

v1::ControlReply Runtime::control(const v1::Control& control) {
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
    if (!running_.load())
        return refuse(control, "the loop is not running");
    auto request = std::make_shared<ControlRequest>();
    request->control = control;
    auto future = request->reply.get_future();
    if (!controls_.tryPush(request))
        return refuse(control, "busy: too many control requests queued");
    if (future.wait_for(kControlTimeout) != std::future_status::ready)
        return refuse(control, "timed out waiting for the loop");
    v1::ControlReply reply = future.get();
    if (reply.ok())
        *reply.mutable_status() = status();
    return reply;
}

} // namespace handd::runtime
