// The devices of the [[hand]] tables: each hand's glove by its spec, the trackers shared by device.
#include "daemon/app/hand_devices.hpp"

#include "config/config_error.hpp"
#include "daemon/app/tracker_set.hpp"

namespace handd::app {
namespace {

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

Devices openHands(const std::vector<HandOptions>& hands) {
    checkHands(hands);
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

} // namespace handd::app
