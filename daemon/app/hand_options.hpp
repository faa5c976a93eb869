// The config file's [[hand]] tables: each hand's side, devices, files and tracker mounting.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "model/types.hpp"

namespace handd::app {

struct Options;

// One hand as the daemon opens it: from a [[hand]] table, or from the single-hand flags and
// keys (--glove, --tracker, --hand, --calibration, [tracker]). docs/configuration.md, "Two
// hands", explains each key.
struct HandOptions {
    std::string origin; // "FILE: hand[1]", or "" for the single-hand form
    std::optional<model::Side> side;
    std::string side_origin; // "FILE: hand[1].side"
    std::string glove = "sim";
    std::string glove_origin = "--glove";
    std::string tracker = "sim";
    std::string tracker_origin = "--tracker";
    std::string hand_file;        // empty: the default hand
    std::string calibration_file; // empty: the glove layout's defaults
    // Over the [tracker] table's, for this hand's tracker alone (a device of its own).
    std::optional<model::Pose> tracker_from_wrist;
    std::optional<model::Pose> world_from_transmitter;
    std::optional<model::Vec3> hemisphere;
    std::optional<double> metres_per_unit;

    bool operator==(const HandOptions&) const = default;
};

// "left" or "right", as the tables and messages say it.
inline const char* sideName(model::Side side) {
    return side == model::Side::Left ? "left" : "right";
}

// At most this many [[hand]] tables (model::kMaxHands).
inline constexpr std::size_t kMaxHandTables = 2;

// The [[hand]] array of `file`; throws ConfigError "FILE: hand[1].glove: expected ...".
std::vector<HandOptions> readHandTables(const toml::node& node, std::string_view file);

// The hands to open: the [[hand]] tables, or the one hand of the single-hand form.
std::vector<HandOptions> handsOf(const Options& options);

// The device a glove spec names, for "two hands, one glove": a serial glove by its port
// (symlinks resolved), a USB glove by its `serial` key (none: the first found); empty for a
// spec that opens a device of its own (sim).
std::string gloveDevice(const std::string& spec);

// Checks across the hands before anything is opened: two hands on one glove device, hand
// files against the tables' sides. Throws ConfigError naming both origins.
void checkHands(const std::vector<HandOptions>& hands);

} // namespace handd::app
