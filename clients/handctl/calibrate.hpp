// handctl calibrate: guide the user through the calibration poses, write the calibration file.
#pragma once

#include <iosfwd>
#include <string>

#include "handd/client.hpp"

namespace handd::handctl {

struct CalibrateArgs {
    std::string token;
    std::string out;   // the file to write; empty: defaultCalibrationPath() (the guide only)
    std::string pose;  // one step: flat, fist, thumb-out or defaults; empty: the whole guide
    unsigned hand = 0; // the hand whose glove (0 the first; a two-hand daemon's 0 or 1)
};

// $XDG_CONFIG_HOME/handd/calibration.toml, else $HOME/.config/handd/calibration.toml.
std::string defaultCalibrationPath();

// The guide reads a line from `in` before each pose ("" go, "s" skip, "q" quit). Exit status:
// 0 written (or the one step done), 1 nothing written (quit, end of input, the daemon gone),
// 2 a step refused in one-step mode, or the file's path names something other than a regular
// file (refused before the daemon is asked anything). A symlink is followed: its target is
// replaced, not the link.
int runCalibrate(client::Client& c, const CalibrateArgs& args, std::istream& in, std::ostream& out,
                 std::ostream& err);

} // namespace handd::handctl
