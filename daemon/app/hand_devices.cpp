// The devices of the [[hand]] tables: each hand's glove by its spec, the trackers shared by device.
#include "daemon/app/hand_devices.hpp"

#include <optional>

#include <sys/stat.h>

#include "config/config_error.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/tracker_set.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::app {
namespace {

// A serial port as one device spec of the configuration names it.
struct PortUse {
    const std::string& spec;
    const std::string& origin;
    bool tracker = false;
    std::string resolved;        // symlinks resolved; the path as given where it does not resolve
    std::optional<dev_t> device; // its device number, when the path is a character device now
};

std::optional<PortUse> portUse(const std::string& spec, const std::string& origin, bool tracker) {
    const std::string path = serialPortOf(spec);
    if (path.empty())
        return std::nullopt;
    PortUse use{spec, origin, tracker, drivers::devicePath(path), std::nullopt};
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode))
        use.device = st.st_rdev;
    return use;
}

std::string kindOf(const std::string& spec) {
    return spec.substr(0, spec.find(':'));
}

// Why two uses of one port cannot both open it; empty when they share it as one device (the
// sensors of one multi-sensor tracker, which openTrackers groups by kind and resolved path).
std::string conflict(const PortUse& a, const PortUse& b) {
    if (!a.tracker && !b.tracker)
        return "each hand needs a glove of its own";
    if (a.tracker != b.tracker)
        return "a glove and a tracker each need a port of their own";
    if (kindOf(a.spec) != kindOf(b.spec) || !multiSensorKind(a.spec))
        return "one port is one device: two trackers of different kinds cannot share it";
    if (a.resolved == b.resolved)
        return {};
    return "the sensors of one device are shared by specs that name its port by one path (give "
           "both " +
           a.resolved + ")";
}

// The checks one hand's devices need that openDevices makes for the single-hand form.
void checkHand(const HandOptions& h, const drivers::GloveDriver& glove,
               std::optional<model::Side> glove_side) {
    const auto glove_sim = simPlay(h.glove, h.glove_origin);
    const auto tracker_sim = simPlay(h.tracker, h.tracker_origin);
    if (glove_sim && tracker_sim && glove_sim->side != tracker_sim->side)
        throw config::ConfigError(h.tracker_origin + ": " + h.tracker + ": side differs from " +
                                  h.glove_origin + " " + h.glove +
                                  " (give the same side=... to both)");
    // A glove is bound by its spec, never by the side it reports: one that says it is the
    // other hand is on the wrong hand (or the tables name each other's gloves).
    if (h.side && glove_side && *h.side != *glove_side)
        throw config::ConfigError(h.side_origin + ": " + sideName(*h.side) + ", but " +
                                  h.glove_origin + " \"" + glove.spec() + "\" is a " +
                                  sideName(*glove_side) +
                                  " glove (is each glove in its own hand's table?)");
}

} // namespace

void checkPorts(const std::vector<HandOptions>& hands) {
    std::vector<PortUse> uses;
    for (const HandOptions& h : hands)
        for (auto use :
             {portUse(h.glove, h.glove_origin, false), portUse(h.tracker, h.tracker_origin, true)})
            if (use)
                uses.push_back(*use);
    for (std::size_t i = 0; i < uses.size(); ++i)
        for (std::size_t j = i + 1; j < uses.size(); ++j) {
            const PortUse& a = uses[i];
            const PortUse& b = uses[j];
            const bool same = a.resolved == b.resolved || (a.device && a.device == b.device);
            if (!same)
                continue;
            const std::string why = conflict(a, b);
            if (why.empty())
                continue;
            throw config::ConfigError(
                b.origin + " and " + a.origin + ": \"" + b.spec + "\" and \"" + a.spec +
                "\" name one serial port (" + a.resolved +
                (b.resolved == a.resolved ? "" : ", also " + b.resolved) + "): " + why);
        }
}

Devices openHands(const std::vector<HandOptions>& hands) {
    checkHands(hands);
    checkPorts(hands);
    std::vector<TrackerSpec> specs;
    for (const HandOptions& h : hands)
        specs.push_back({h.tracker, h.tracker_origin});
    std::vector<std::unique_ptr<drivers::TrackerDriver>> trackers = openTrackers(specs);
    Devices devices;
    for (std::size_t i = 0; i < hands.size(); ++i) {
        const HandOptions& h = hands[i];
        HandDevice hand;
        hand.glove = openGlove(h.glove, h.glove_origin);
        hand.tracker = std::move(trackers[i]);
        hand.glove_side = sideOf(hand.glove->handedness());
        checkHand(h, *hand.glove, hand.glove_side);
        if (i == 0) {
            devices.glove = std::move(hand.glove);
            devices.tracker = std::move(hand.tracker);
            devices.glove_side = hand.glove_side;
        } else {
            devices.more_hands.push_back(std::move(hand));
        }
    }
    // The built-in scene is hand 0's scenario's, its tracker's first, as for one hand.
    const HandOptions& first = hands.front();
    if (const auto play = simPlay(first.tracker, first.tracker_origin)
                              ? simPlay(first.tracker, first.tracker_origin)
                              : simPlay(first.glove, first.glove_origin)) {
        devices.scenario = play->scenario;
        devices.scenario_side = play->side;
    }
    return devices;
}

Devices openConfigured(const Options& options, bool read_recording) {
    if (!options.hands.empty())
        return openHands(options.hands);
    checkPorts(handsOf(options));
    return openDevices(options.glove, options.glove_origin, options.tracker, options.tracker_origin,
                       read_recording);
}

} // namespace handd::app
