// The side of the model's hand: the hand file's, else the side the glove reports, else right.
#pragma once

#include <optional>
#include <string>

#include "drivers/api/glove_driver.hpp"
#include "model/hand.hpp"

namespace handd::runtime {
class Runtime;
}

namespace handd::app {

// The side the model's hand takes: the hand file's when it sets one, else the glove's when
// it has reported one (CyberGlove `?R`, 5DT info), else right.
drivers::Handedness chooseHandSide(std::optional<model::Side> hand_file, drivers::Handedness glove);

// A glove reports its side only once its start-up has run (after the hand was built), and a
// replugged glove may be another one: serve() polls this every 100 ms, and it replaces the
// runtime's hand (between ticks, recorded like a control) whenever the side to use changes.
class GloveSideWatch {
public:
    // `hand`: the geometry the runtime started with (on its own side), `hand_file_side`: the
    // side the hand file sets, if it does. `index`: the runtime's hand it watches;
    // `table_side_origin`: where a [[hand]] table set the side ("FILE: hand[1].side"), which
    // then is `hand_file_side` and a glove reporting the other is an error, logged.
    GloveSideWatch(model::HandGeometry hand, std::optional<model::Side> hand_file_side,
                   int index = 0, std::string table_side_origin = {});
    void poll(runtime::Runtime& rt);

private:
    model::HandGeometry hand_;
    std::optional<model::Side> file_side_;
    int index_ = 0;
    std::string table_side_origin_;
    drivers::Handedness current_; // the side the runtime's hand is on
    drivers::Handedness last_reported_ = drivers::Handedness::Unknown;
};

} // namespace handd::app
