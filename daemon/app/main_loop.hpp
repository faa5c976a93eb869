// The main thread while the daemon runs: signals, reload, status line, systemd status and watchdog.
#pragma once

#include <csignal>
#include <string>
#include <vector>

#include "daemon/app/hand_side.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/reload_worker.hpp"
#include "daemon/app/scene_rewind.hpp"
#include "daemon/app/service_notify.hpp"

namespace handd::runtime {
class Runtime;
}
namespace handd::server {
class Server;
}

namespace handd::app {

// The signals the main thread takes with sigtimedwait; every other thread blocks them.
sigset_t daemonSignals(); // SIGINT, SIGTERM, SIGHUP

class MainLoop {
public:
    // `argv` is parsed again on SIGHUP: the same flags over the config file as it is now.
    // `sides`: one watch of each hand's glove side (hand_side.hpp).
    MainLoop(Options options, int argc, char** argv, runtime::Runtime& rt, server::Server& server,
             SceneRewind& rewind, DeviceStates& devices, std::vector<GloveSideWatch> sides);

    // READY=1, then until SIGINT/SIGTERM, --duration or the end of a replay.
    void run();

private:
    void requestReload(std::int64_t now_ns);
    void startReload(std::int64_t now_ns);
    void pollReload(std::int64_t now_ns);
    void applyReload(ReloadRead& read);
    void reloadFailed(const std::string& error);
    void everyWake(std::int64_t now_ns);
    std::string serviceStatus();

    Options options_;
    int argc_;
    char** argv_;
    runtime::Runtime& rt_;
    server::Server& server_;
    SceneRewind& rewind_;
    DeviceStates& devices_;
    // Each model hand follows the side its glove reports, unless a file fixes it (hand_side.hpp).
    std::vector<GloveSideWatch> sides_;
    ServiceNotifier notifier_;
    WatchdogGate watchdog_;
    std::string glove_spec_, tracker_spec_;
    std::int64_t next_status_line_ns_ = 0;
    std::int64_t next_service_status_ns_ = 0;
    bool said_stalled_ = false;
    int record_states_ = 0; // the recorders' states in the last STATUS=
    // SIGHUP: read on the worker's thread, applied here (main_loop.cpp, reload).
    ReloadWorker reload_;
    bool reload_again_ = false; // a SIGHUP came while a reload was being read
    std::uint64_t reload_failures_ = 0;
};

} // namespace handd::app
