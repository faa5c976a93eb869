// handd as a whole: flags + config file -> devices, scene, runtime loop and socket server.
#include "daemon/app/daemon.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>

#include "config/calibration_file.hpp"
#include "config/config_error.hpp"
#include "config/hand_file.hpp"
#include "config/scene_file.hpp"
#include "daemon/app/driver_table.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/status_line.hpp"
#include "daemon/protocol/convert.hpp"
#include "daemon/runtime/runtime.hpp"
#include "daemon/server/server.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "wire/clock/clock.hpp"

#ifndef HANDD_VERSION
#define HANDD_VERSION "0.0.0"
#endif

namespace handd::app {
namespace {

// The starting scene: the scene file, else the sim scenario's own, else none (a replay
// brings its own).
std::vector<model::Object> startingScene(const Options& o, const Devices& d, std::string& source) {
    std::vector<model::Object> scene;
    if (!o.scene.empty()) {
        try {
            scene = config::loadSceneFile(o.scene, o.params.mu_max);
        } catch (const config::ConfigError& e) {
            // The scene's own messages start with its file; add where it was named.
            throw config::ConfigError(std::string(e.what()) + " (scene from " + o.scene_origin +
                                      ")");
        }
        source = o.scene;
        return scene;
    }
    if (!d.scenario.empty()) {
        scene = sim::makeScenario(d.scenario, d.scenario_side)->scene();
        if (o.mu_max)
            for (auto& object : scene)
                object.mu_max = *o.mu_max;
        source = "sim:" + d.scenario;
    }
    return scene;
}

// The control token: the first line of a file the daemon's user can read, at least 16
// characters so that it cannot be guessed in a few tries.
std::string readToken(const std::string& path) {
    std::ifstream in(path);
    std::string token;
    if (!in || !std::getline(in, token))
        throw config::ConfigError(path + ": auth token file: expected a readable file whose "
                                         "first line is the token");
    while (!token.empty() && (token.back() == '\r' || token.back() == ' '))
        token.pop_back();
    if (token.size() < 16)
        throw config::ConfigError(path + ": auth token: expected at least 16 characters");
    return token;
}

// A simulated scenario loops, but the objects it moved stay where it left them: a pressed
// box would end out of reach for good. So each time the scenario starts over, its built-in
// scene is loaded again, through the ordinary control path (recorded, so replays match).
class SceneRewind {
public:
    SceneRewind(const Devices& devices, const Options& options) {
        if (devices.scenario.empty() || !options.scene.empty() || devices.recording)
            return;
        const auto scenario = sim::makeScenario(devices.scenario, devices.scenario_side);
        duration_s_ = scenario->duration();
        for (const model::Object& object : scenario->scene()) {
            model::Object o = object;
            if (options.mu_max)
                o.mu_max = *options.mu_max;
            protocol::toProto(o, *control_.mutable_load_scene()->add_objects());
        }
    }

    void poll(runtime::Runtime& rt, std::int64_t now_ns) {
        if (duration_s_ <= 0.0)
            return;
        const double t = static_cast<double>(now_ns - sim::scenarioOriginNs()) * 1e-9;
        const auto loop = static_cast<std::int64_t>(t / duration_s_);
        if (loop <= loops_)
            return;
        loops_ = loop;
        const v1::ControlReply reply = rt.control(control_);
        spdlog::info("scenario loop {}: {}", loop, reply.message());
    }

private:
    double duration_s_ = 0.0;
    std::int64_t loops_ = 0;
    v1::Control control_;
};

std::vector<wire::Endpoint> endpoints(const Options& o) {
    if (o.listen.empty())
        return {wire::defaultTcpEndpoint(), wire::Endpoint::unix(wire::defaultUnixSocketPath())};
    std::vector<wire::Endpoint> out;
    for (const auto& text : o.listen)
        out.push_back(wire::Endpoint::parse(text)); // validated by parseOptions
    return out;
}

// The runtime as the server sees it: the only bridge between the two.
class RuntimeHooks final : public server::DaemonHooks {
public:
    explicit RuntimeHooks(runtime::Runtime& rt)
        : rt_(rt) {}
    v1::Welcome welcome() override { return rt_.welcome(); }
    v1::ControlReply control(const v1::Control& control) override { return rt_.control(control); }

private:
    runtime::Runtime& rt_;
};

// The hand: the hand file's geometry (or the default one) on the side the hand file gives,
// else the side the glove reports, else right. A hand file and a glove that disagree are a
// configuration error: the model would mirror every posture the glove reads.
model::HandGeometry handFor(const Options& options, const Devices& devices) {
    config::HandFile file{model::HandGeometry::defaults(), std::nullopt};
    if (!options.hand_file.empty())
        file = config::loadHandFile(options.hand_file);
    if (file.side && devices.glove_side && *file.side != *devices.glove_side)
        throw config::ConfigError(options.hand_file + ": side: the file says " +
                                  (*file.side == model::Side::Left ? "left" : "right") + " but " +
                                  options.glove_origin + " " + options.glove + " is a " +
                                  (*devices.glove_side == model::Side::Left ? "left" : "right") +
                                  " glove");
    return model::onSide(file.hand,
                         file.side.value_or(devices.glove_side.value_or(model::Side::Right)));
}

// The runtime on the devices (or the recording) the options name, with its model and scene.
std::unique_ptr<runtime::Runtime> makeRuntime(const Options& options, Devices& devices) {
    runtime::RuntimeConfig config;
    config.rate_hz = options.rate_hz;
    config.realtime_priority = static_cast<int>(options.realtime_priority);
    config.model.hand = handFor(options, devices);
    if (!options.calibration_file.empty())
        config.calibration = config::loadCalibration(options.calibration_file);
    config.model.params = options.params;
    config.scene = startingScene(options, devices, config.scene_source);
    config.daemon_version = HANDD_VERSION;
    config.record_input = options.record_input;
    config.record_frames = options.record_frames;
    if (!devices.recording)
        return std::make_unique<runtime::Runtime>(config, std::move(devices.glove),
                                                  std::move(devices.tracker));
    if (!options.record_input.empty())
        throw config::ConfigError("--record-input: not available while replaying");
    // A recording carries the hand and the calibration it was made with.
    if (!options.hand_file.empty() || !options.calibration_file.empty())
        throw config::ConfigError(
            "--hand/--calibration: a replay uses the recording's own hand and calibration");
    return std::make_unique<runtime::Runtime>(config, std::move(*devices.recording));
}

server::ServerConfig serverConfig(const Options& options) {
    server::ServerConfig config = options.server;
    config.listen = endpoints(options);
    config.io_threads =
        options.io_threads > 0
            ? static_cast<int>(options.io_threads)
            : static_cast<int>(std::clamp(std::thread::hardware_concurrency() / 2, 1u, 4u));
    if (!options.auth_token_file.empty())
        config.auth_token = readToken(options.auth_token_file);
    return config;
}

// Until a signal, --duration or the end of a replay: the scenario rewind and the status line.
void serve(const Options& options, const sigset_t& signals, runtime::Runtime& rt,
           server::Server& server, SceneRewind& rewind) {
    const std::int64_t start_ns = wire::monotonicNs();
    std::int64_t next_status_ns = start_ns + 1'000'000'000;
    for (;;) {
        const timespec wait{0, 100'000'000};
        const int sig = sigtimedwait(&signals, nullptr, &wait);
        if (sig == SIGINT || sig == SIGTERM) {
            spdlog::info("signal {}: stopping", sig);
            return;
        }
        const std::int64_t now = wire::monotonicNs();
        if (options.duration_s > 0 &&
            now - start_ns >= static_cast<std::int64_t>(options.duration_s * 1e9))
            return;
        rewind.poll(rt, now);
        if (rt.finished()) {
            spdlog::info("replay finished");
            return;
        }
        if (options.status && now >= next_status_ns) {
            next_status_ns += 1'000'000'000;
            const auto stats = server.stats();
            std::fprintf(stderr, "%s\n",
                         statusLine(rt.snapshot(), {stats.clients, stats.frames_dropped}).c_str());
        }
    }
}

int run(const Options& options) {
    Devices devices =
        openDevices(options.glove, options.glove_origin, options.tracker, options.tracker_origin);
    // Signals are taken by sigtimedwait in serve(); every thread started from here on
    // inherits the mask, so none of them is interrupted by a SIGINT meant for the daemon.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    SceneRewind rewind(devices, options);
    std::unique_ptr<runtime::Runtime> rt = makeRuntime(options, devices);
    RuntimeHooks hooks(*rt);
    server::Server server(serverConfig(options), hooks);
    server.start();
    rt->setPublishers(
        {[&server](std::shared_ptr<const v1::Frame> frame) { server.publish(std::move(frame)); },
         [&server](const v1::Event& event) { server.publishEvent(event); }});
    rt->start();
    serve(options, signals, *rt, server, rewind);
    rt->stop();
    server.stop();
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    auto outcome = parseOptions(argc, argv, HANDD_VERSION);
    if (!outcome.options) {
        (outcome.to_stderr ? std::cerr : std::cout) << outcome.output << std::flush;
        return outcome.exit_code;
    }
    try {
        return run(*outcome.options);
    } catch (const config::ConfigError& e) {
        std::cerr << "handd: " << e.what() << std::endl;
        return kUsageExit;
    } catch (const std::exception& e) {
        std::cerr << "handd: " << e.what() << std::endl;
        return 1;
    }
}

} // namespace handd::app
