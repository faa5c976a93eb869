// The side of the model's hand: the hand file's, else the side the glove reports, else right.
#pragma once

#include <optional>

#include "daemon/model/hand.hpp"
#include "handd/drivers/glove_driver.hpp"

namespace handd::runtime {
class Runtime;
}

namespace handd::app {

// The side the model's hand takes: the hand file's when it sets one, else the glove's when
// it has reported one (CyberGlove `?R`, 5DT info), else right.
drivers::Handedness chooseHandSide(std::optional<drivers::Handedness> hand_file,
                                   drivers::Handedness glove);

// The hand geometry on `side`, or nullopt when this build cannot make it. THE ONE FUNCTION TO
// WIRE AT THE MERGE OF model-e2e: its model::onSide(hand, model::Side) mirrors the geometry for
// a left hand. Until then the model has the right hand only: Right returns `hand`, Left nullopt.
std::optional<model::HandGeometry> handOnSide(const model::HandGeometry& hand,
                                              drivers::Handedness side);

// A glove reports its side only once its start-up has run (after the hand was built), and a
// replugged glove may be another one: serve() polls this every 100 ms, and it replaces the
// runtime's hand (between ticks, recorded like a control) whenever the side to use changes.
class GloveSideWatch {
public:
    // `hand`: the geometry the runtime started with, on `hand_file_side` (else right).
    GloveSideWatch(model::HandGeometry hand, std::optional<drivers::Handedness> hand_file_side);
    void poll(runtime::Runtime& rt);

private:
    model::HandGeometry hand_;
    std::optional<drivers::Handedness> file_side_;
    drivers::Handedness current_; // the side the runtime's hand is on
    drivers::Handedness last_reported_ = drivers::Handedness::Unknown;
};

} // namespace handd::app
