// The config file's [tracker] table: where the tracker's transmitter and sensor sit, its filter.
#include "daemon/app/tracker_options.hpp"

#include <array>
#include <string>
#include <utility>

#include "config/parameter_toml.hpp"
#include "config/toml_read.hpp"

namespace handd::app {
namespace {

using config::tomlread::Where;
namespace tomlread = config::tomlread;

constexpr const char* kPoseKeys = "a table { position = [x, y, z], orientation = [w, x, y, z] }";

} // namespace

model::Pose readPose(const toml::node& node, const Where& at) {
    const toml::table* table = node.as_table();
    if (!table)
        tomlread::fail(at, kPoseKeys);
    model::Pose out;
    for (const auto& [key, value] : *table) {
        const Where here{at.file, at.key + "." + std::string(key.str())};
        if (key == "position") {
            const auto p = tomlread::numbers<3>(value, here);
            out.position = model::Vec3(p[0], p[1], p[2]);
        } else if (key == "orientation") {
            const auto q = tomlread::numbers<4>(value, here);
            const model::Quat raw(q[0], q[1], q[2], q[3]);
            const double norm = glm::length(raw);
            if (!(norm > 1e-9))
                tomlread::fail(here, "a non-zero quaternion [w, x, y, z]");
            out.orientation = raw / norm;
        } else {
            tomlread::fail(here, "no such key (known: position, orientation)");
        }
    }
    return out;
}

std::optional<model::Vec3> hemisphereAxis(std::string_view name) {
    static const std::array<std::pair<std::string_view, model::Vec3>, 6> kAxes{{
        {"forward", {1.0, 0.0, 0.0}},
        {"aft", {-1.0, 0.0, 0.0}},
        {"right", {0.0, 1.0, 0.0}},
        {"left", {0.0, -1.0, 0.0}},
        {"lower", {0.0, 0.0, 1.0}},
        {"upper", {0.0, 0.0, -1.0}},
    }};
    for (const auto& [word, axis] : kAxes)
        if (word == name)
            return axis;
    return std::nullopt;
}

std::optional<double> metresPerUnit(std::string_view name) {
    if (name == "m")
        return 1.0;
    if (name == "cm")
        return 0.01;
    if (name == "mm")
        return 0.001;
    if (name == "in")
        return 0.0254;
    return std::nullopt;
}

void applyTrackerTable(const toml::table& table, std::string_view file, TrackerOptions& out,
                       model::Params& params) {
    for (const auto& [key, node] : table) {
        const std::string k(key.str());
        const Where at{file, "tracker." + k};
        if (const config::ParameterSpec* spec = config::findParameter("tracker", k)) {
            config::readParameter(*spec, node, at, params);
            continue;
        }
        out.given = true;
        if (k == "spec") {
            out.spec = tomlread::string(node, at);
        } else if (k == "world_from_transmitter") {
            out.world_from_transmitter = readPose(node, at);
        } else if (k == "tracker_from_wrist") {
            out.tracker_from_wrist = readPose(node, at);
        } else if (k == "hemisphere") {
            const std::string word = tomlread::string(node, at);
            out.hemisphere = hemisphereAxis(word);
            if (!out.hemisphere)
                tomlread::fail(at,
                               "forward, aft, right, left, lower or upper (got \"" + word + "\")");
        } else if (k == "units") {
            const std::string word = tomlread::string(node, at);
            const auto scale = metresPerUnit(word);
            if (!scale)
                tomlread::fail(at, "m, cm, mm or in (got \"" + word + "\")");
            out.metres_per_unit = *scale;
        } else {
            tomlread::fail(at, "no such key (known: spec, world_from_transmitter, "
                               "tracker_from_wrist, hemisphere, units, " +
                                   config::parameterKeys("tracker") + ")");
        }
    }
}

} // namespace handd::app
