// handd-fake's command line.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/handd_fake/motion.hpp"

namespace handd::fake {

struct FakeOptions {
    // Devices (each gets one pty).
    std::optional<int> cyberglove; // sensors: 18 or 22
    int cybergloves = 1;           // how many: "cyberglove", "cyberglove2", ... each a pty
    std::optional<int> fivedt;     // model: 5 or 16
    bool fivedt_ten_bytes = false;
    std::optional<int> flock; // birds on the FBB
    bool flock_ert = false;
    bool flock_asleep = false;
    std::optional<int> fastrak; // stations
    bool left = false;
    double rate_hz = 0.0;

    Motion motion;
    std::map<std::string, std::string> captures; // device -> capture file to stream

    // Faults.
    double garbage_every_s = 0.0;
    int garbage_bytes = 24;
    unsigned seed = 1;
    double unplug_after_s = 0.0;
    double replug_after_s = 0.0;
    std::vector<std::string> fault_devices; // empty: all

    std::string dir;
    bool control = false;
    double duration_s = 0.0;

    // --write-capture mode.
    std::string write_capture;
    std::string out_path;
    std::string expected_path;
    int records = 40;
    int garbage_records = 0; // garbage before every Kth record
    int error_at = -1;       // cyberglove: that record carries "e s"
    bool timestamp = false;  // cyberglove: 'D 1' before streaming
    bool status = false;     // cyberglove: 'U 1'
    std::string format;      // flock: quaternion|angles; fastrak: binary|ascii
};

// Returns the exit status to use when the program should stop (0 for --help), or
// nullopt to go on.
std::optional<int> parseOptions(int argc, char** argv, FakeOptions& out);

} // namespace handd::fake
