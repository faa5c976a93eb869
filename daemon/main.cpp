// handd: flags + config file -> devices, scene, runtime loop and socket server; stops on signals.
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>

#include <spdlog/spdlog.h>

#include "daemon/driver_table.hpp"
#include "daemon/runtime/clock.hpp"
#include "daemon/runtime/config_error.hpp"
#include "daemon/runtime/options.hpp"
#include "daemon/runtime/runtime.hpp"
#include "daemon/runtime/scene_file.hpp"
#include "daemon/runtime/status_line.hpp"
#include "daemon/scenarios/scenario.hpp"
#include "daemon/server/server.hpp"

#ifndef HANDD_VERSION
#define HANDD_VERSION "0.0.0"
#endif

namespace {

using namespace handd;

constexpr double kDefaultMu = 0.5;

// The starting scene: the scene file, else the sim scenario's own, else none (a replay
// brings its own).
std::vector<model::Object> startingScene(const runtime::Options& o, const daemon::Devices& d,
                                         std::string& source) {
    std::vector<model::Object> scene;
    if (!o.scene.empty()) {
        try {
            scene = runtime::loadSceneFile(o.scene, o.mu_max.value_or(kDefaultMu));
        } catch (const runtime::ConfigError& e) {
            // The scene's own messages start with its file; add where it was named.
            throw runtime::ConfigError(std::string(e.what()) + " (scene from " + o.scene_origin +
                                       ")");
        }
        source = o.scene;
        return scene;
    }
    if (!d.scenario.empty()) {
        scene = scenarios::makeScenario(d.scenario)->scene();
        if (o.mu_max)
            for (auto& object : scene)
                object.mu_max = *o.mu_max;
        source = "sim:" + d.scenario;
    }
    return scene;
}

std::vector<server::Endpoint> endpoints(const runtime::Options& o) {
    if (o.listen.empty())
        return {server::defaultTcpEndpoint(),
                server::Endpoint::unix(server::defaultUnixSocketPath())};
    std::vector<server::Endpoint> out;
    for (const auto& text : o.listen)
        out.push_back(server::Endpoint::parse(text)); // validated by parseOptions
    return out;
}

int run(const runtime::Options& options) {
    daemon::Devices devices = daemon::openDevices(options.glove, options.glove_origin,
                                                  options.tracker, options.tracker_origin);
    runtime::RuntimeConfig config;
    config.rate_hz = options.rate_hz;
    config.model.hand = model::HandGeometry::defaults();
    config.model.params = options.params;
    config.scene = startingScene(options, devices, config.scene_source);
    config.daemon_version = HANDD_VERSION;
    config.record_input = options.record_input;
    config.record_frames = options.record_frames;

    // Signals are taken by sigtimedwait below; every thread started from here on inherits
    // the mask, so none of them is interrupted by a SIGINT meant for the daemon.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    const bool replaying = devices.recording.has_value();
    std::unique_ptr<runtime::Runtime> rt;
    if (replaying) {
        if (!options.record_input.empty())
            throw runtime::ConfigError("--record-input: not available while replaying");
        rt = std::make_unique<runtime::Runtime>(config, std::move(*devices.recording));
    } else {
        rt = std::make_unique<runtime::Runtime>(config, std::move(devices.glove),
                                                std::move(devices.tracker));
    }

    server::ServerConfig server_config;
    server_config.listen = endpoints(options);
    server::Server server(server_config, *rt);
    server.start();
    rt->setPublishers(
        {[&server](std::shared_ptr<const v1::Frame> frame) { server.publish(std::move(frame)); },
         [&server](const v1::Event& event) { server.publishEvent(event); }});
    rt->start();

    const std::int64_t start_ns = runtime::monotonicNs();
    std::int64_t next_status_ns = start_ns + 1'000'000'000;
    for (;;) {
        const timespec wait{0, 100'000'000};
        const int sig = sigtimedwait(&signals, nullptr, &wait);
        if (sig == SIGINT || sig == SIGTERM) {
            spdlog::info("signal {}: stopping", sig);
            break;
        }
        const std::int64_t now = runtime::monotonicNs();
        if (options.duration_s > 0 &&
            now - start_ns >= static_cast<std::int64_t>(options.duration_s * 1e9))
            break;
        if (rt->finished()) {
            spdlog::info("replay finished");
            break;
        }
        if (options.status && now >= next_status_ns) {
            next_status_ns += 1'000'000'000;
            const auto stats = server.stats();
            std::fprintf(
                stderr, "%s\n",
                runtime::statusLine(rt->snapshot(), {stats.clients, stats.frames_dropped}).c_str());
        }
    }
    rt->stop();
    server.stop();
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    auto outcome = runtime::parseOptions(argc, argv, HANDD_VERSION);
    if (!outcome.options) {
        (outcome.to_stderr ? std::cerr : std::cout) << outcome.output << std::flush;
        return outcome.exit_code;
    }
    try {
        return run(*outcome.options);
    } catch (const runtime::ConfigError& e) {
        std::cerr << "handd: " << e.what() << std::endl;
        return runtime::kUsageExit;
    } catch (const std::exception& e) {
        std::cerr << "handd: " << e.what() << std::endl;
        return 1;
    }
}
