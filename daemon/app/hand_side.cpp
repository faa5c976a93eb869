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

GloveSideWatch::GloveSideWatch(model::HandGeometry hand, std::optional<model::Side> hand_file_side,
                               int index, std::string table_side_origin)
    : hand_(std::move(hand))
    , file_side_(hand_file_side)
    , index_(index)
    , table_side_origin_(std::move(table_side_origin))
    , current_(handedness(hand_.side)) {}

void GloveSideWatch::poll(runtime::Runtime& rt) {
    const drivers::Handedness reported = rt.gloveHandedness(index_);
    if (reported == last_reported_ || reported == drivers::Handedness::Unknown)
        return;
    last_reported_ = reported;
    const drivers::Handedness side = chooseHandSide(file_side_, reported);
    if (side != reported && !table_side_origin_.empty()) {
        // Hands are bound by their gloves' specs: a glove that says it is the other hand is
        // on the wrong hand, or the tables name each other's gloves. The model keeps the
        // table's side, and says so loudly.
        log::app().error("hand {}: its glove reports a {} hand, but {} says {}: the model keeps "
                         "{} (is each glove in its own hand's table?)",
                         index_, drivers::handednessName(reported), table_side_origin_,
                         drivers::handednessName(side), drivers::handednessName(side));
        return;
    }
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
    const v1::ControlReply reply = rt.replaceHand(index_, hand);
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
