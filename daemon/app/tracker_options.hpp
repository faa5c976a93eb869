// The config file's [tracker] table: where the tracker's transmitter and sensor sit, its filter.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "config/toml_read.hpp"
#include "model/params.hpp"
#include "model/types.hpp"

namespace handd::app {

// docs/configuration.md, "The tracker in the scene", explains each key with a worked example.
// TOML cannot have both `tracker = "SPEC"` and a [tracker] table, so the table takes the spec
// too, as `spec`.
struct TrackerOptions {
    std::optional<std::string> spec;
    model::Pose world_from_transmitter;            // identity: the transmitter is the origin
    std::optional<model::Pose> tracker_from_wrist; // the sensor's mounting; over the hand file's
    std::optional<model::Vec3> hemisphere;         // unit axis, transmitter frame
    double metres_per_unit = 1.0;                  // units: what the driver's positions are in
    bool given = false; // a key besides the filter's was there (a replay refuses it)

    bool operator==(const TrackerOptions&) const = default;
};

// Throws ConfigError "FILE: tracker.KEY: expected ...". The filter's keys (filter, min_cutoff,
// beta, d_cutoff) are rows of the parameter table ("tracker.beta"): they go to `params`,
// change at run time as parameters do, and are not the placement (`given` stays as it was).
void applyTrackerTable(const toml::table& table, std::string_view file, TrackerOptions& out,
                       model::Params& params);

// { position = [x, y, z], orientation = [w, x, y, z] }: both optional, the orientation
// normalised; throws ConfigError naming `at` (the [tracker] table's poses, a [[hand]]'s).
model::Pose readPose(const toml::node& node, const config::tomlread::Where& at);

// The hemisphere words of the Flock (docs/devices.md), for any tracker: forward +x, aft -x,
// right +y, left -y, lower +z, upper -z of the transmitter frame (z points down).
std::optional<model::Vec3> hemisphereAxis(std::string_view name);
// m, cm, mm, in: metres per unit.
std::optional<double> metresPerUnit(std::string_view name);

} // namespace handd::app
