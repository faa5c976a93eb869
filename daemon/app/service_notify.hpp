// systemd's notify protocol: READY once listening, STATUS with the devices, WATCHDOG from the loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "handd/v1/handd.pb.h"

namespace handd::app {

// Pings only for a loop that moves: the loop's heartbeat must have advanced since the last
// ping. A loop stuck in the model or a control stops the pings although the main thread
// still runs, and systemd restarts the service after WatchdogSec= (Restart=on-failure).
class WatchdogGate {
public:
    explicit WatchdogGate(std::int64_t interval_ns)
        : interval_ns_(interval_ns) {}

    // True when a ping is due at `now_ns` and the heartbeat advanced since the last one.
    bool due(std::uint64_t heartbeat, std::int64_t now_ns);
    bool stalled() const { return stalled_; } // the last check found the loop standing still

private:
    std::int64_t interval_ns_;
    std::int64_t next_ns_ = 0;
    std::uint64_t last_heartbeat_ = 0;
    bool pinged_ = false;
    bool stalled_ = false;
};

// The devices as the loop's events report them, for STATUS=: written on the loop thread,
// read by the main thread.
class DeviceStates {
public:
    void update(const v1::DeviceEvent& event);
    // e.g. "glove sim:demo connected, tracker sim:demo LOST"; `changed` is cleared.
    std::string text(const std::string& glove_spec, const std::string& tracker_spec);
    bool changed() const { return changed_.load(std::memory_order_acquire); }

private:
    // -1 no event yet, 0 lost, 1 connected
    std::atomic<int> glove_{-1}, tracker_{-1};
    std::atomic<bool> changed_{false};
};

// sd_notify(3) when $NOTIFY_SOCKET is set; nothing otherwise. Main thread only.
class ServiceNotifier {
public:
    ServiceNotifier();
    bool watchdogEnabled() const { return watchdog_usec_ > 0; }
    std::uint64_t watchdogUsec() const { return watchdog_usec_; }

    void ready(const std::string& status);
    void status(const std::string& text); // sent when it differs from the last one
    void reloading();
    void reloaded(const std::string& status);
    void stopping();
    void watchdog();

private:
    void send(const std::string& message);
    std::uint64_t watchdog_usec_ = 0;
    std::string last_status_;
};

} // namespace handd::app
