// A looping sim scenario's built-in scene, loaded again each time the scenario starts over.
#include "daemon/app/scene_rewind.hpp"

#include <unordered_map>

#include "daemon/log/log.hpp"
#include "daemon/runtime/runtime.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "messages/convert.hpp"

namespace handd::app {

SceneRewind::SceneRewind(const Devices& devices, const Options& options) {
    if (devices.scenario.empty() || !options.scene.empty() || devices.recording)
        return;
    const auto scenario = sim::makeScenario(devices.scenario, devices.scenario_side);
    duration_s_ = scenario->duration();
    scene_ = scenario->scene();
    mu_max_ = options.mu_max;
}

void SceneRewind::reloaded(const Options& options) {
    if (!options.scene.empty())
        duration_s_ = 0.0;
    mu_max_ = options.mu_max;
}

void SceneRewind::poll(runtime::Runtime& rt, std::int64_t now_ns) {
    if (duration_s_ <= 0.0)
        return;
    const double t = static_cast<double>(now_ns - sim::scenarioOriginNs()) * 1e-9;
    const auto loop = static_cast<std::int64_t>(t / duration_s_);
    if (loop <= loops_)
        return;
    loops_ = loop;
    // The objects go back to their places; their friction stays what it runs at now (a
    // `handctl set mu_max`, for all of them or one, outlives the pass), else the config's.
    std::unordered_map<int, double> running;
    v1::Control ask;
    ask.mutable_status();
    const v1::ControlReply now = rt.control(ask);
    for (const v1::Object& o : now.status().scene().objects())
        running[o.id()] = o.mu_max();
    v1::Control control;
    for (const model::Object& object : scene_) {
        model::Object o = object;
        if (const auto it = running.find(o.id); it != running.end())
            o.mu_max = it->second;
        else if (mu_max_)
            o.mu_max = *mu_max_;
        messages::toProto(o, *control.mutable_load_scene()->add_objects());
    }
    const v1::ControlReply reply = rt.control(control);
    log::app().info("scenario loop {}: {}", loop, reply.message());
}

} // namespace handd::app
