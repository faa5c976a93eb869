// The main thread while the daemon runs: signals, reload, status line, systemd status and watchdog.
#include "daemon/app/main_loop.hpp"

#include <cstdio>
#include <ctime>

#include <fmt/format.h>

#include "config/config_error.hpp"
#include "daemon/app/reload.hpp"
#include "daemon/app/status_line.hpp"
#include "daemon/log/log.hpp"
#include "daemon/runtime/runtime.hpp"
#include "daemon/server/server.hpp"
#include "os/clock.hpp"

#ifndef HANDD_VERSION
#define HANDD_VERSION "0.0.0"
#endif

namespace handd::app {
namespace {

constexpr std::int64_t kWakeNs = 100'000'000;            // the main thread's poll
constexpr std::int64_t kServiceStatusNs = 5'000'000'000; // STATUS= refresh

// Pings at half the watchdog interval, as sd_watchdog_enabled(3) advises; 0: no watchdog.
std::int64_t watchdogInterval(const ServiceNotifier& notifier) {
    return notifier.watchdogEnabled() ? static_cast<std::int64_t>(notifier.watchdogUsec()) * 500
                                      : 0;
}

} // namespace

sigset_t daemonSignals() {
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGHUP);
    return signals;
}

MainLoop::MainLoop(Options options, int argc, char** argv, runtime::Runtime& rt,
                   server::Server& server, SceneRewind& rewind, DeviceStates& devices,
                   std::vector<GloveSideWatch> sides)
    : options_(std::move(options))
    , argc_(argc)
    , argv_(argv)
    , rt_(rt)
    , server_(server)
    , rewind_(rewind)
    , devices_(devices)
    , sides_(std::move(sides))
    , watchdog_(watchdogInterval(notifier_)) {
    v1::Control status;
    status.mutable_status();
    const v1::ControlReply reply = rt_.control(status);
    // Hand 0's devices (the first of each role) name the daemon's in STATUS=.
    for (const auto& d : reply.status().devices())
        if (std::string& spec = d.role() == v1::DEVICE_ROLE_GLOVE ? glove_spec_ : tracker_spec_;
            spec.empty())
            spec = d.spec();
    if (notifier_.watchdogEnabled()) {
        const double period_us = 1e6 / options_.rate_hz;
        log::app().info("watchdog: a ping every {} ms while the loop ticks",
                        notifier_.watchdogUsec() / 2000);
        if (period_us * 2 > static_cast<double>(notifier_.watchdogUsec()) / 2)
            log::app().warn("watchdog: WatchdogSec= is shorter than four ticks at {} Hz; the "
                            "service may be restarted while the loop is healthy",
                            options_.rate_hz);
    }
}

std::string MainLoop::serviceStatus() {
    const runtime::LoopSnapshot s = rt_.snapshot();
    const server::ServerStats stats = server_.stats();
    const bool recording = s.input_record_state != runtime::RecordState::Off ||
                           s.frame_record_state != runtime::RecordState::Off;
    return fmt::format("{}; loop {:.1f} Hz, {} missed; {} clients{}{}",
                       devices_.text(glove_spec_, tracker_spec_), s.measured_rate_hz, s.missed,
                       stats.clients, recording ? "; " + recordingText(s) : std::string(),
                       reload_failures_ > 0 ? fmt::format("; reloads failed: {}", reload_failures_)
                                            : std::string());
}

void MainLoop::run() {
    const sigset_t signals = daemonSignals();
    const std::int64_t start_ns = os::monotonicNs();
    next_status_line_ns_ = start_ns + 1'000'000'000;
    next_service_status_ns_ = start_ns + kServiceStatusNs;
    notifier_.ready(serviceStatus());
    for (;;) {
        const timespec wait{0, kWakeNs};
        const int sig = sigtimedwait(&signals, nullptr, &wait);
        if (sig == SIGINT || sig == SIGTERM) {
            log::app().info("signal {} ({}): stopping", sig, sig == SIGINT ? "SIGINT" : "SIGTERM");
            notifier_.stopping();
            return;
        }
        const std::int64_t now = os::monotonicNs();
        if (sig == SIGHUP)
            requestReload(now);
        pollReload(now);
        if (options_.duration_s > 0 &&
            now - start_ns >= static_cast<std::int64_t>(options_.duration_s * 1e9)) {
            notifier_.stopping();
            return;
        }
        rewind_.poll(rt_, now);
        for (GloveSideWatch& side : sides_)
            side.poll(rt_);
        if (rt_.finished()) {
            if (rt_.failure().empty()) // a failed loop is reported by run()
                log::app().info("replay finished{}", rt_.replayEndNote());
            notifier_.stopping();
            return;
        }
        everyWake(now);
    }
}

// The status line, STATUS= (when a device came or went, else every few seconds), and the
// watchdog ping when the loop moved.
void MainLoop::everyWake(std::int64_t now_ns) {
    if (options_.status && now_ns >= next_status_line_ns_) {
        next_status_line_ns_ += 1'000'000'000;
        const auto stats = server_.stats();
        std::fprintf(stderr, "%s%s\n", deviceLine(rt_.deviceStatus()).c_str(),
                     statusLine(rt_.snapshot(),
                                {stats.clients, stats.frames_dropped, stats.written_frames,
                                 stats.written_p99_ns, stats.written_max_ns},
                                reload_failures_)
                         .c_str());
    }
    // A recording that fails or stalls is told at once too, as a device that comes or goes.
    const runtime::LoopSnapshot s = rt_.snapshot();
    const int record_states =
        static_cast<int>(s.input_record_state) * 4 + static_cast<int>(s.frame_record_state);
    if (devices_.changed() || record_states != record_states_ ||
        now_ns >= next_service_status_ns_) {
        record_states_ = record_states;
        next_service_status_ns_ = now_ns + kServiceStatusNs;
        notifier_.status(serviceStatus());
    }
    if (!notifier_.watchdogEnabled())
        return;
    if (watchdog_.due(rt_.heartbeat(), now_ns)) {
        notifier_.watchdog();
        said_stalled_ = false;
    } else if (watchdog_.stalled() && !said_stalled_) {
        said_stalled_ = true;
        log::runtime().critical("watchdog: the loop has not ticked for {} ms; not pinging, "
                                "systemd will restart the service",
                                notifier_.watchdogUsec() / 2000);
    }
}

// SIGHUP: the command line and the config file parsed again, as at start, on the reload
// worker's thread (a file never holds the signals or the watchdog); one read at a time, a
// SIGHUP meanwhile reads again once that one is done.
void MainLoop::requestReload(std::int64_t now_ns) {
    if (reload_.reading()) {
        reload_again_ = true;
        log::config().info("SIGHUP: a reload is being read; another follows it");
        return;
    }
    startReload(now_ns);
}

void MainLoop::startReload(std::int64_t now_ns) {
    notifier_.reloading();
    log::config().info("SIGHUP: reloading {}", options_.config_file.empty()
                                                   ? std::string("(no config file)")
                                                   : options_.config_file);
    ReloadInput input{std::vector<std::string>(argv_, argv_ + argc_), options_, HANDD_VERSION};
    if (const std::string refused = reload_.start(std::move(input), now_ns); !refused.empty())
        reloadFailed(refused);
}

void MainLoop::pollReload(std::int64_t now_ns) {
    std::optional<ReloadRead> read = reload_.poll(now_ns);
    if (!read)
        return;
    if (read->fresh)
        applyReload(*read);
    else
        reloadFailed(read->error);
    if (reload_again_) {
        reload_again_ = false;
        startReload(now_ns);
    }
}

void MainLoop::reloadFailed(const std::string& error) {
    ++reload_failures_;
    log::config().error("reload failed, the running configuration is kept: {}", error);
    notifier_.reloaded(serviceStatus());
}

// Everything was read and checked by the worker, with the checks the loop makes; the loop
// applies the controls all at once or none (refused only when it cannot take them: busy,
// stopped, replaying). Then the running options keep their old values, so that the next
// reload sends them again.
void MainLoop::applyReload(ReloadRead& read) {
    for (const auto& change : read.plan.restart_only)
        log::config().warn("reload: {}: needs a restart, not applied", change);
    std::string refused;
    const v1::ControlReply reply = rt_.controlAll(read.plan.controls);
    if (!reply.ok())
        refused = reply.message();
    if (!refused.empty()) {
        read.fresh->params = options_.params;
        read.fresh->mu_max = options_.mu_max;
        read.fresh->scene = options_.scene;
        read.fresh->scene_origin = options_.scene_origin;
    }
    options_ = afterReload(options_, *read.fresh);
    // Not the loop's: a rotated token applies even when the loop refuses the controls.
    applyServerFiles(read.plan.server_files, options_, server_);
    log::configure({options_.log_target, options_.log_level, nullptr});
    rewind_.reloaded(options_);
    std::string applied;
    for (const auto& change : read.plan.applied)
        applied += (applied.empty() ? "" : ", ") + change;
    if (!refused.empty()) {
        ++reload_failures_;
        log::config().error("reload not applied, the loop refused it: {} (it would have "
                            "applied: {}); the running configuration is kept",
                            refused, applied);
    } else {
        log::config().info(
            "reload done: {}{}", applied.empty() ? "nothing changed" : applied,
            read.reads > 1 ? fmt::format(" (read {} times: a file changed meanwhile)", read.reads)
                           : std::string());
    }
    notifier_.reloaded(serviceStatus());
}

} // namespace handd::app
