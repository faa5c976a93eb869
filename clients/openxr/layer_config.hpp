// The layer's config file: where handd is, where its scene sits in the stage, when a hand is lost.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace handd::openxr {

// The environment variable naming the config file, and the file read without it.
inline constexpr const char* kConfigEnv = "HANDD_OPENXR_CONFIG";
inline constexpr const char* kDefaultConfigPath = "/etc/handd/openxr-layer.toml";

struct LayerConfig {
    std::string endpoint; // empty: the client library's default Unix socket
    // handd's scene frame from the runtime's STAGE space: a point p in stage coordinates is
    // world_from_stage * p in handd's scene.
    glm::dvec3 stage_position_in_world{0.0};
    glm::dquat world_from_stage_rotation{1.0, 0.0, 0.0, 0.0};
    // A hand whose frame is further than this from the time asked for is not active (handd
    // stopped sending, or the time is outside the frames kept).
    std::int64_t max_frame_age_ns = 500'000'000;
    // A tracker whose sample is stale and older than this is lost: the hand is not active.
    // Stale but younger: the joints are valid (the last pose) but not tracked.
    std::int64_t tracker_lost_after_ns = 500'000'000;
};

// A config file that cannot be used: the file, the key and what was expected.
class LayerConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The config at `path`; a file that does not exist gives the defaults. Throws
// LayerConfigError for a file that exists and is wrong (syntax, unknown key, bad value).
LayerConfig loadLayerConfig(const std::string& path);
// The path: $HANDD_OPENXR_CONFIG, else kDefaultConfigPath.
std::string layerConfigPath();

} // namespace handd::openxr
