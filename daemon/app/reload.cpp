// SIGHUP: the options read again; what may change at run time becomes controls, the rest waits.
#include "daemon/app/reload.hpp"

#include <sstream>

#include "config/config_error.hpp"
#include "config/parameters.hpp"
#include "config/scene_file.hpp"
#include "daemon/app/hand_devices.hpp"

namespace handd::app {
namespace {

template <typename T> std::string text(const T& value) {
    std::ostringstream s;
    s << value;
    return s.str();
}

std::string text(const std::vector<std::string>& values) {
    std::string out = "[";
    for (const auto& v : values)
        out += (out.size() > 1 ? ", " : "") + v;
    return out + "]";
}

// Every option bound at start, as (name, running value, fresh value).
void restartOnly(const Options& a, const Options& b, std::vector<std::string>& out) {
    auto check = [&](const char* name, const std::string& was, const std::string& now) {
        if (was != now)
            out.push_back(std::string(name) + " " + was + " -> " + now);
    };
    check("listen", text(a.listen), text(b.listen));
    check("rate", text(a.rate_hz), text(b.rate_hz));
    check("realtime_priority", text(a.realtime_priority), text(b.realtime_priority));
    check("glove", a.glove, b.glove);
    check("tracker", a.tracker, b.tracker);
    check("hand", a.hand_file, b.hand_file);
    check("calibration", a.calibration_file, b.calibration_file);
    if (!(a.hands == b.hands))
        out.push_back("[[hand]] tables changed");
    // The placement keys alone: `spec` is the tracker's (above), and `given` says only that
    // the table had some key.
    const TrackerOptions& p = a.tracker_placement;
    const TrackerOptions& q = b.tracker_placement;
    std::string placement;
    for (const auto& [key, changed] :
         {std::pair{"world_from_transmitter",
                    !(p.world_from_transmitter == q.world_from_transmitter)},
          {"tracker_from_wrist", !(p.tracker_from_wrist == q.tracker_from_wrist)},
          {"hemisphere", !(p.hemisphere == q.hemisphere)},
          {"units", p.metres_per_unit != q.metres_per_unit}})
        if (changed)
            placement += (placement.empty() ? "" : ", ") + std::string(key);
    if (!placement.empty())
        out.push_back("[tracker] placement changed (" + placement + ")");
    check("record_input", a.record_input, b.record_input);
    check("log_target", std::string(log::targetName(a.log_target)),
          std::string(log::targetName(b.log_target)));
    // The whole [server] table, key by key, through the parser's own list of its keys.
    const auto was = serverKeyValues(a);
    const auto now = serverKeyValues(b);
    for (std::size_t i = 0; i < was.size(); ++i)
        check(("server." + was[i].first).c_str(), was[i].second, now[i].second);
}

// The devices a reload would leave to the next start, checked as that start will check them
// (openConfigured: the same parsers, the same checks across devices, the same messages), so
// that a file the start would refuse fails the reload instead of being reported as needing a
// restart. Only when they changed: the running ones passed at start. Nothing is opened: the
// drivers are made and dropped without a start.
void checkChangedDevices(const Options& running, const Options& fresh) {
    if (handsOf(running) == handsOf(fresh))
        return;
    try {
        openConfigured(fresh, false);
    } catch (const config::ConfigError&) {
        throw;
    } catch (const std::exception& e) { // what would stop the start with exit status 1
        throw config::ConfigError(e.what());
    }
}

} // namespace

ReloadPlan planReload(const Options& running, const Options& fresh) {
    checkChangedDevices(running, fresh);
    ReloadPlan plan;
    restartOnly(running, fresh, plan.restart_only);
    for (const config::ParameterSpec& spec : config::parameters()) {
        const std::string was = config::valueText(spec, running.params);
        const std::string now = config::valueText(spec, fresh.params);
        if (was == now)
            continue;
        v1::Control control;
        *control.mutable_set_parameter() = config::parseParameter(spec.name, now);
        plan.controls.push_back(std::move(control));
        plan.applied.push_back(std::string(spec.name) + " " + was + " -> " + now);
    }
    if (!fresh.scene.empty()) {
        v1::Control control;
        try {
            config::loadSceneFile(fresh.scene, fresh.params.mu_max, *control.mutable_load_scene());
        } catch (const config::ConfigError& e) {
            throw config::ConfigError(std::string(e.what()) + " (scene from " + fresh.scene_origin +
                                      ")");
        }
        plan.applied.push_back("scene " + fresh.scene + " (" +
                               std::to_string(control.load_scene().objects_size()) + " objects)");
        plan.controls.push_back(std::move(control));
    }
    plan.server_files = planServerFiles(running, fresh);
    for (const std::string& change : plan.server_files.applied)
        plan.applied.push_back(change);
    if (running.log_level != fresh.log_level)
        plan.applied.push_back("log_level " + std::string(log::levelName(running.log_level)) +
                               " -> " + std::string(log::levelName(fresh.log_level)));
    return plan;
}

Options afterReload(const Options& running, const Options& fresh) {
    Options next = running;
    next.config_file = fresh.config_file;
    next.scene = fresh.scene;
    next.scene_origin = fresh.scene_origin;
    next.params = fresh.params;
    next.mu_max = fresh.mu_max;
    next.log_level = fresh.log_level;
    return next;
}

} // namespace handd::app
