// The side of the model's hand: the hand file's, else the side the glove reports, else right.
#include "daemon/app/hand_side.hpp"

#include "daemon/log/log.hpp"
#include "daemon/runtime/runtime.hpp"

namespace handd::app {

namespace {

drivers::Handedness handedness(model::Side side) {
    return side == model::Side::Left ? drivers::Handedness::Left : drivers::Handedness::Right;
}

} // namespace

drivers::Handedness chooseHandSide(std::optional<model::Side> hand_file,
                                   drivers::Handedness glove) {
    if (hand_file)
        return handedness(*hand_file);
    if (glove != drivers::Handedness::Unknown)
        return glove;
    return drivers::Handedness::Right;
}

GloveSideWatch::GloveSideWatch(model::HandGeometry hand, std::optional<model::Side> hand_file_side)
    : hand_(std::move(hand))
    , file_side_(hand_file_side)
    , current_(handedness(hand_.side)) {}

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
    // Mirrored from the geometry the runtime started with, whichever side that was on.
    const model::HandGeometry hand = model::onSide(
        hand_, side == drivers::Handedness::Left ? model::Side::Left : model::Side::Right);
    const v1::ControlReply reply = rt.replaceHand(hand);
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
