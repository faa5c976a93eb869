// The layer's config file: where handd is, where its scene sits in the stage, when a hand is lost.
#include "clients/openxr/layer_config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <toml++/toml.h>

namespace handd::openxr {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& what) {
    throw LayerConfigError(path + ": " + key + ": " + what);
}

std::array<double, 4> numbers(const toml::node& node, std::size_t n, const std::string& path,
                              const std::string& key) {
    const toml::array* array = node.as_array();
    if (array == nullptr || array->size() != n)
        fail(path, key, "expected an array of " + std::to_string(n) + " numbers");
    std::array<double, 4> out{};
    for (std::size_t i = 0; i < n; ++i) {
        const std::optional<double> v = (*array)[i].value<double>();
        if (!v || !std::isfinite(*v))
            fail(path, key, "expected an array of " + std::to_string(n) + " finite numbers");
        out[i] = *v;
    }
    return out;
}

std::int64_t milliseconds(const toml::node& node, const std::string& path, const std::string& key) {
    const std::optional<double> v = node.value<double>();
    if (!v || !(*v > 0.0) || *v > 60'000.0)
        fail(path, key, "expected a number of milliseconds in (0, 60000]");
    return static_cast<std::int64_t>(*v * 1e6);
}

void readStage(const toml::table& table, const std::string& path, LayerConfig& config) {
    for (const auto& [key, node] : table) {
        const std::string name = "world_from_stage." + std::string(key.str());
        if (key.str() == "position") {
            const auto p = numbers(node, 3, path, name);
            config.stage_position_in_world = {p[0], p[1], p[2]};
        } else if (key.str() == "orientation") {
            // OpenXR's order, x y z w, as XrQuaternionf.
            const auto q = numbers(node, 4, path, name);
            const glm::dquat rotation(q[3], q[0], q[1], q[2]);
            const double norm = glm::length(rotation);
            if (std::abs(norm - 1.0) > 1e-3)
                fail(path, name,
                     "expected a unit quaternion [x, y, z, w] (its norm is " +
                         std::to_string(norm) + ")");
            config.world_from_stage_rotation = rotation / norm;
        } else {
            fail(path, name, "unknown key (position, orientation)");
        }
    }
}

} // namespace

std::string layerConfigPath() {
    const char* env = std::getenv(kConfigEnv);
    return env != nullptr && *env != '\0' ? std::string(env) : std::string(kDefaultConfigPath);
}

LayerConfig loadLayerConfig(const std::string& path) {
    LayerConfig config;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        return config;
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw LayerConfigError(path + ":" + std::to_string(e.source().begin.line) + ": " +
                               std::string(e.description()));
    }
    for (const auto& [key, node] : root) {
        const std::string name(key.str());
        if (name == "endpoint") {
            const std::optional<std::string> v = node.value<std::string>();
            if (!v)
                fail(path, name, "expected a string (\"unix:PATH\" or \"tcp://HOST:PORT\")");
            config.endpoint = *v;
        } else if (name == "max_frame_age_ms") {
            config.max_frame_age_ns = milliseconds(node, path, name);
        } else if (name == "tracker_lost_after_ms") {
            config.tracker_lost_after_ns = milliseconds(node, path, name);
        } else if (name == "world_from_stage") {
            const toml::table* table = node.as_table();
            if (table == nullptr)
                fail(path, name, "expected a table (position, orientation)");
            readStage(*table, path, config);
        } else {
            fail(path, name,
                 "unknown key (endpoint, max_frame_age_ms, tracker_lost_after_ms, "
                 "world_from_stage)");
        }
    }
    return config;
}

} // namespace handd::openxr
