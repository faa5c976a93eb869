// The side of the model's hand: the hand file's, else the side the glove reports, else right.
#include "daemon/app/hand_side.hpp"

#include "daemon/log/log.hpp"
#include "daemon/runtime/runtime.hpp"

namespace handd::app {

drivers::Handedness chooseHandSide(std::optional<drivers::Handedness> hand_file,
                                   drivers::Handedness glove) {
    if (hand_file && *hand_file != drivers::Handedness::Unknown)
        return *hand_file;
    if (glove != drivers::Handedness::Unknown)
        return glove;
    return drivers::Handedness::Right;
}

std::optional<model::HandGeometry> handOnSide(const model::HandGeometry& hand,
                                              drivers::Handedness side) {
    if (side == drivers::Handedness::Left)
        return std::nullopt;
    return hand;
}

GloveSideWatch::GloveSideWatch(model::HandGeometry hand,
                               std::optional<drivers::Handedness> hand_file_side)
    : hand_(std::move(hand))
    , file_side_(hand_file_side)
    , current_(chooseHandSide(hand_file_side, drivers::Handedness::Unknown)) {}

void GloveSideWatch::poll(runtime::Runtime& rt) {
    const drivers::Handedness reported = rt.gloveHandedness();
    if (reported == last_reported_ || reported == drivers::Handedness::Unknown)
        return;
    last_reported_ = reported;
    const drivers::Handedness side = chooseHandSide(file_side_, reported);
    if (side != reported) {
        log::app().warn("the glove reports a {} hand, the hand file says {}: the model keeps the "
                        "hand file's",
                        drivers::handednessName(reported), drivers::handednessName(side));
        return;
    }
    if (side == current_)
        return;
    const auto hand = handOnSide(hand_, side);
    if (!hand) {
        log::app().warn("the glove reports a {} hand, but this build's hand model is {}-handed "
                        "only: the model's hand stays {}",
                        drivers::handednessName(side), drivers::handednessName(current_),
                        drivers::handednessName(current_));
        return;
    }
    const v1::ControlReply reply = rt.replaceHand(*hand);
    if (!reply.ok()) {
        log::app().warn("the glove reports a {} hand; the model's hand was not replaced: {}",
                        drivers::handednessName(side), reply.message());
        last_reported_ = drivers::Handedness::Unknown; // try again at the next poll
        return;
    }
    current_ = side;
    log::app().info("the glove reports a {} hand: the model's hand is {} now",
                    drivers::handednessName(side), drivers::handednessName(side));
}

} // namespace handd::app
