// systemd's notify protocol: READY once listening, STATUS with the devices, WATCHDOG from the loop.
#include "daemon/app/service_notify.hpp"

#include <systemd/sd-daemon.h>

#include "daemon/log/log.hpp"

namespace handd::app {

bool WatchdogGate::due(std::uint64_t heartbeat, std::int64_t now_ns) {
    if (now_ns < next_ns_)
        return false;
    next_ns_ = now_ns + interval_ns_;
    if (pinged_ && heartbeat == last_heartbeat_) {
        stalled_ = true;
        return false;
    }
    pinged_ = true;
    last_heartbeat_ = heartbeat;
    stalled_ = false;
    return true;
}

void DeviceStates::update(const v1::DeviceEvent& event) {
    std::atomic<int>& state = event.role() == v1::DEVICE_ROLE_GLOVE ? glove_ : tracker_;
    state.store(event.connected() ? 1 : 0, std::memory_order_relaxed);
    changed_.store(true, std::memory_order_release);
}

std::string DeviceStates::text(const std::string& glove_spec, const std::string& tracker_spec) {
    changed_.store(false, std::memory_order_relaxed);
    auto one = [](const char* role, const std::string& spec, int state) {
        return std::string(role) + " " + spec +
               (state < 0    ? " waiting"
                : state == 0 ? " LOST"
                             : " connected");
    };
    return one("glove", glove_spec, glove_.load(std::memory_order_relaxed)) + ", " +
           one("tracker", tracker_spec, tracker_.load(std::memory_order_relaxed));
}

ServiceNotifier::ServiceNotifier() {
    std::uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) > 0)
        watchdog_usec_ = usec;
}

void ServiceNotifier::send(const std::string& message) {
    const int r = sd_notify(0, message.c_str());
    if (r < 0)
        log::app().warn("sd_notify: {}", std::error_code(-r, std::generic_category()).message());
}

void ServiceNotifier::ready(const std::string& status) {
    last_status_ = status;
    send("READY=1\nSTATUS=" + status);
}

void ServiceNotifier::status(const std::string& text) {
    if (text == last_status_)
        return;
    last_status_ = text;
    send("STATUS=" + text);
}

void ServiceNotifier::reloading() {
    send("RELOADING=1\nSTATUS=reloading the configuration");
}

void ServiceNotifier::reloaded(const std::string& status) {
    last_status_ = status;
    send("READY=1\nSTATUS=" + status);
}

void ServiceNotifier::stopping() {
    send("STOPPING=1\nSTATUS=stopping");
}

void ServiceNotifier::watchdog() {
    send("WATCHDOG=1");
}

} // namespace handd::app
