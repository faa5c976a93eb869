// handd as a whole: flags + config file -> devices, scene, runtime loop and socket server.
#include "daemon/app/daemon.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

#include "config/calibration_file.hpp"
#include "config/config_error.hpp"
#include "config/hand_file.hpp"
#include "config/scene_file.hpp"
#include "daemon/app/driver_table.hpp"
#include "daemon/app/file_limit.hpp"
#include "daemon/app/hand_devices.hpp"
#include "daemon/app/main_loop.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/recording_paths.hpp"
#include "daemon/app/scene_rewind.hpp"
#include "daemon/app/server_files.hpp"
#include "daemon/app/service_notify.hpp"
#include "daemon/app/socket_activation.hpp"
#include "daemon/log/log.hpp"
#include "daemon/runtime/recording_check.hpp"
#include "daemon/runtime/runtime.hpp"
#include "daemon/server/server.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "messages/convert.hpp"
#include "os/clock.hpp"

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

std::vector<wire::Endpoint> endpoints(const Options& o) {
    if (o.listen.empty())
        return {wire::defaultTcpEndpoint(), wire::Endpoint::unix(wire::defaultUnixSocketPath())};
    std::vector<wire::Endpoint> out;
    for (const auto& text : o.listen)
        out.push_back(wire::Endpoint::parse(text)); // validated by parseOptions
    return out;
}

// One hand as the daemon builds it: its options, its hand file, its glove's side at opening.
struct HandPlan {
    HandOptions options;
    config::HandFile file;
    std::optional<model::Side> glove_side;
};

// The hand file (the defaults when none is given), its side checked against the [[hand]]
// table's and against the glove's when the glove knows it at opening: a disagreement would
// mirror every posture the glove reads, so it is a configuration error.
config::HandFile handFile(const HandOptions& hand, std::optional<model::Side> glove_side) {
    config::HandFile file{model::HandGeometry::defaults(), std::nullopt};
    if (!hand.hand_file.empty())
        file = config::loadHandFile(hand.hand_file);
    if (file.side && hand.side && *file.side != *hand.side)
        throw config::ConfigError(hand.hand_file + ": side: the file says " + sideName(*file.side) +
                                  " but " + hand.side_origin + " says " + sideName(*hand.side));
    if (file.side && glove_side && *file.side != *glove_side)
        throw config::ConfigError(hand.hand_file + ": side: the file says " + sideName(*file.side) +
                                  " but " + hand.glove_origin + " " + hand.glove + " is a " +
                                  sideName(*glove_side) + " glove");
    return file;
}

// The side that fixes a hand, which its glove's report does not override: the table's, else
// the hand file's.
std::optional<model::Side> fixedSide(const HandPlan& plan) {
    return plan.options.side ? plan.options.side : plan.file.side;
}

// The model's hand: on the table's or the file's side, else the glove's, else right.
model::HandGeometry handFor(const HandPlan& plan) {
    return model::onSide(plan.file.hand,
                         fixedSide(plan).value_or(plan.glove_side.value_or(model::Side::Right)));
}

// One plan per hand the devices drive: the [[hand]] tables', or the single-hand form's for
// hand 0 and, for a hand its devices add (a two-hand sim scenario from one spec), hand 0's
// options without its hand file, on its own glove's side.
std::vector<HandPlan> planHands(const Options& options, const Devices& devices) {
    std::vector<HandPlan> plans;
    const std::vector<HandOptions> hands = handsOf(options);
    for (std::size_t h = 0; h < 1 + devices.more_hands.size(); ++h) {
        const std::optional<model::Side> glove_side =
            h == 0 ? devices.glove_side : devices.more_hands[h - 1].glove_side;
        HandOptions hand = h < hands.size() ? hands[h] : hands.front();
        if (h >= hands.size()) {
            hand.hand_file.clear();
            hand.calibration_file.clear();
            hand.side = glove_side;
        }
        plans.push_back({hand, handFile(hand, glove_side), glove_side});
        const std::optional<model::HandGeometry>& sim_hand =
            h == 0 ? devices.sim_hand : devices.more_hands[h - 1].sim_hand;
        if (sim_hand && hand.hand_file.empty())
            plans.back().file.hand = *sim_hand;
    }
    return plans;
}

// A hand's tracker in the scene: the [tracker] table's placement (a transmitter shared by
// the hands), with what the hand's own table says of its tracker over it.
runtime::TrackerPlacement placementFor(const TrackerOptions& tracker, const HandOptions& hand) {
    runtime::TrackerPlacement p;
    p.world_from_transmitter = hand.world_from_transmitter.value_or(tracker.world_from_transmitter);
    p.metres_per_unit = hand.metres_per_unit.value_or(tracker.metres_per_unit);
    p.hemisphere = hand.hemisphere ? hand.hemisphere : tracker.hemisphere;
    return p;
}

// The runtime checks this too, without the file's name to give: here the refusal names the
// file and its key, as every configuration error does.
void checkCalibrationLayout(const model::Calibration& calibration,
                            const drivers::GloveDriver& glove, const std::string& file) {
    const std::string layout(model::layoutName(calibration.layout));
    if (layout != glove.layout())
        throw config::ConfigError(file + ": layout: expected " + glove.layout() +
                                  ", the layout of " + glove.spec() + " (the file says " + layout +
                                  ")");
}

// The runtime on the devices (or the recording) the options name, with its model and scene.
std::unique_ptr<runtime::Runtime> makeRuntime(const Options& options, Devices& devices,
                                              const std::vector<HandPlan>& hands) {
    runtime::RuntimeConfig config;
    config.rate_hz = options.rate_hz;
    config.realtime_priority = static_cast<int>(options.realtime_priority);
    const TrackerOptions& tracker = options.tracker_placement;
    config.model.hand_count = static_cast<int>(hands.size());
    for (std::size_t h = 0; h < hands.size(); ++h) {
        const HandPlan& plan = hands[h];
        config.model.hands[h] = handFor(plan);
        // The sensor's mounting belongs to the rig (the hand's table, else [tracker]); a hand
        // file's is the fallback.
        if (plan.options.tracker_from_wrist)
            config.model.hands[h].tracker_from_wrist = *plan.options.tracker_from_wrist;
        else if (tracker.tracker_from_wrist)
            config.model.hands[h].tracker_from_wrist = *tracker.tracker_from_wrist;
        config.tracker_placements[h] = placementFor(tracker, plan.options);
        if (!plan.options.calibration_file.empty()) {
            config.calibrations[h] = config::loadCalibration(plan.options.calibration_file);
            const drivers::GloveDriver* glove =
                h == 0 ? devices.glove.get() : devices.more_hands[h - 1].glove.get();
            if (glove)
                checkCalibrationLayout(*config.calibrations[h], *glove,
                                       plan.options.calibration_file);
        }
    }
    config.model.params = options.params;
    config.scene = startingScene(options, devices, config.scene_source);
    config.daemon_version = HANDD_VERSION;
    config.record_input = options.record_input;
    config.record_frames = options.record_frames;
    config.fail_after_ticks = options.fail_after_ticks;
    if (!devices.recording && devices.more_hands.empty())
        return std::make_unique<runtime::Runtime>(config, std::move(devices.glove),
                                                  std::move(devices.tracker));
    if (!devices.recording) {
        std::vector<runtime::HandDevices> live(1);
        live[0].glove = std::move(devices.glove);
        live[0].tracker = std::move(devices.tracker);
        for (HandDevice& hand : devices.more_hands)
            live.push_back({std::move(hand.glove), std::move(hand.tracker)});
        return std::make_unique<runtime::Runtime>(config, std::move(live));
    }
    if (!options.record_input.empty())
        throw config::ConfigError("--record-input: not available while replaying");
    // A recording carries the hand and the calibration it was made with.
    if (!options.hand_file.empty() || !options.calibration_file.empty())
        throw config::ConfigError(
            "--hand/--calibration: a replay uses the recording's own hand and calibration");
    if (tracker.given)
        throw config::ConfigError(options.config_file +
                                  ": [tracker]: a replay uses the recording's own tracker "
                                  "placement and mounting");
    return std::make_unique<runtime::Runtime>(config, std::move(*devices.recording));
}

// One watch per hand of the side its glove reports (hand_side.hpp).
std::vector<GloveSideWatch> sideWatches(runtime::Runtime& rt, const std::vector<HandPlan>& hands) {
    std::vector<GloveSideWatch> out;
    for (std::size_t h = 0; h < hands.size() && static_cast<int>(h) < rt.handCount(); ++h)
        out.emplace_back(rt.hand(static_cast<int>(h)), fixedSide(hands[h]), static_cast<int>(h),
                         hands[h].options.side ? hands[h].options.side_origin : std::string());
    return out;
}

} // namespace

// A fan-out above the loop could delay a tick: the io threads stay below it, and with the
// loop at normal scheduling (0) so do they.
int ioPriorityBelowLoop(int io_priority, int loop_priority, const std::string& io_origin) {
    const int allowed = std::max(0, loop_priority - 1);
    if (io_priority <= allowed)
        return io_priority;
    // The default lowered is the documented behaviour (a loop at 0 takes the io threads
    // with it): worth a warning only when the operator asked for the priority.
    if (io_origin.empty())
        log::app().info("io threads at priority {} instead of the default {}: never above the "
                        "loop's realtime_priority {} (0: normal scheduling)",
                        allowed, io_priority, loop_priority);
    else
        log::app().warn("{} {} lowered to {}: the io threads run below the loop "
                        "(realtime_priority {})",
                        io_origin, io_priority, allowed, loop_priority);
    return allowed;
}

namespace {

// The server's configuration, its files read and checked (tokens, TLS: server_files.hpp) into
// `options` too, which the reload compares with. Before any device opens or thread starts, so
// that a bad file is a configuration error at once.
server::ServerConfig serverConfig(Options& options) {
    std::vector<server::InheritedListener> inherited = listenersFromSystemd();
    const std::vector<wire::Endpoint> listen =
        inherited.empty() ? endpoints(options) : std::vector<wire::Endpoint>{};
    if (!inherited.empty() && !options.listen.empty())
        log::app().warn("{}: not used: systemd passed {} listening sockets", options.listen_origin,
                        inherited.size());
    loadServerFiles(options, listen); // systemd's listeners are plain: no tls:// among them
    server::ServerConfig config = options.server;
    config.inherited = std::move(inherited);
    config.listen = listen;
    config.io_realtime_priority = ioPriorityBelowLoop(options.server.io_realtime_priority,
                                                      static_cast<int>(options.realtime_priority),
                                                      options.io_realtime_priority_origin);
    config.io_threads =
        options.io_threads > 0
            ? static_cast<int>(options.io_threads)
            : static_cast<int>(std::clamp(std::thread::hardware_concurrency() / 2, 1u, 4u));
    if (config.require_read_token && config.read_token.empty())
        throw config::ConfigError(options.config_file +
                                  ": server.require_read_token needs server.read_token_file");
    const std::string origin = options.config_file.empty()
                                   ? std::string("server.max_clients (default)")
                                   : options.config_file + ": server.max_clients";
    const FileLimit limit = ensureFileLimit(config.max_clients, origin);
    if (limit.raised)
        log::app().info("RLIMIT_NOFILE raised to {} for {} clients", limit.soft,
                        config.max_clients);
    return config;
}

int run(const Options& given, int argc, char** argv) {
    log::configure({given.log_target, given.log_level, nullptr});
    // A reader gone from stderr's pipe (or from any descriptor written without
    // MSG_NOSIGNAL) is an error to handle where it happens, not a reason to die.
    std::signal(SIGPIPE, SIG_IGN);
    // With the [server] files' tokens and TLS context, as the reload compares them.
    Options options = given;
    server::ServerConfig server_config = serverConfig(options);
    // The single-hand form opens as it always did; [[hand]] tables each their own devices
    // (openConfigured: the checks a reload makes of changed specs).
    checkRecordingPaths(options);
    Devices devices = openConfigured(options);
    if (devices.recording) {
        // Every value the recording will feed the model, checked before the first tick.
        const std::string problem = runtime::recordingProblem(*devices.recording);
        if (!problem.empty())
            throw config::ConfigError(options.glove_origin + ": " +
                                      options.glove.substr(options.glove.find(':') + 1) + ": " +
                                      problem);
    }
    // Signals are taken by sigtimedwait in the main loop; every thread started from here on
    // inherits the mask, so none of them is interrupted by a signal meant for the daemon.
    const sigset_t signals = daemonSignals();
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    SceneRewind rewind(devices, options);
    const std::vector<HandPlan> hands = planHands(options, devices);
    std::unique_ptr<runtime::Runtime> rt = makeRuntime(options, devices, hands);
    // The runtime and the server meet here and only here: the server asks the runtime for
    // the Welcome and to apply controls, the runtime hands its frames and events to the server.
    runtime::Runtime& runtime = *rt;
    server::Server server(std::move(server_config),
                          {[&runtime] { return runtime.welcome(); },
                           [&runtime](const v1::Control& c, std::int64_t received_ns) {
                               return runtime.control(c, received_ns);
                           }});
    server.start();
    DeviceStates device_states;
    // STATUS= names hand 0's glove and tracker (MainLoop): only their events move it; with two
    // hands, hand 1's devices are in the status and the status line.
    v1::Control status;
    status.mutable_status();
    const v1::Status at_start = rt->control(status).status();
    const std::string glove0 = at_start.devices_size() > 0 ? at_start.devices(0).spec() : "";
    const std::string tracker0 = at_start.devices_size() > 1 ? at_start.devices(1).spec() : "";
    const bool one_hand = rt->handCount() == 1;
    rt->setPublishers(
        {[&server](std::shared_ptr<const v1::Frame> frame) { server.publish(std::move(frame)); },
         [&server, &device_states, one_hand, glove0, tracker0](const v1::Event& event) {
             if (event.has_device() &&
                 (one_hand ||
                  event.device().spec() ==
                      (event.device().role() == v1::DEVICE_ROLE_GLOVE ? glove0 : tracker0)))
                 device_states.update(event.device());
             server.publishEvent(event);
         },
         [&server](wire::SharedBytes encoded) { server.publishEncoded(std::move(encoded)); }});
    rt->start();
    MainLoop(options, argc, argv, *rt, server, rewind, device_states, sideWatches(*rt, hands))
        .run();
    // The loop first: recorders are flushed and closed once it has stopped ticking.
    rt->stop();
    server.stop();
    if (const std::string failure = rt->failure(); !failure.empty()) {
        log::flush(); // the runtime's own report of it first
        std::cerr << "handd: the loop stopped: " << failure << std::endl;
        return 1;
    }
    // A recording asked for and not made whole is the run's failure (docs/recording.md).
    if (const std::string problem = rt->recordingProblem(); !problem.empty()) {
        log::app().error("stopped; exit status 1: {}", problem);
        return 1;
    }
    log::app().info("stopped");
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    auto outcome = parseOptions(argc, argv, HANDD_VERSION);
    if (!outcome.options) {
        (outcome.to_stderr ? std::cerr : std::cout) << outcome.output << std::flush;
        return outcome.exit_code;
    }
    int status = 0;
    try {
        status = run(*outcome.options, argc, argv);
    } catch (const config::ConfigError& e) {
        log::flush(); // what was logged before comes first
        std::cerr << "handd: " << e.what() << std::endl;
        status = kUsageExit;
    } catch (const server::UnsafeSocketFolder& e) { // the listen endpoint's, as configured
        log::flush();
        std::cerr << "handd: " << e.what() << std::endl;
        status = kUsageExit;
    } catch (const std::exception& e) {
        log::flush();
        std::cerr << "handd: " << e.what() << std::endl;
        status = 1;
    }
    log::shutdown();
    return status;
}

} // namespace handd::app
