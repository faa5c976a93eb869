// handd-dds's settings: /etc/handd/handd-dds.toml, then the command line (docs/dds.md).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "clients/dds/bridge/topics.hpp"

namespace handd::dds {

// A topic as this bridge publishes it: the table's row with the file's changes.
struct TopicSetting {
    std::string ros_name;
    QosSpec qos;
    double rate_hz = 0; // 0: every tick
    bool enabled = true;
    // tf and markers: every object re-sent at least this often, a slice of the scene per
    // sample beside the objects that changed (ObjectSchedule); 0: every object every sample.
    double objects_refresh_hz = 1.0;
};

struct BridgeConfig {
    std::string connect; // the daemon's endpoint; empty: its default Unix socket
    std::uint32_t domain_id = 0;
    std::string ns = "handd"; // the ROS namespace of every relative topic name
    std::string world_frame = "world";
    std::string frame_prefix = "handd_"; // of every joint and frame name this daemon gives
    std::array<TopicSetting, kTopicCount> topics;
    std::uint32_t reconnect_max_ms = 2000; // back-off ceiling while the daemon is away

    const TopicSetting& topic(TopicId id) const { return topics[static_cast<std::size_t>(id)]; }
};

// A file that cannot be used; what() names the file, the key and why.
class BridgeConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The table's defaults.
BridgeConfig defaultConfig();
// The defaults with `path`'s settings; throws BridgeConfigError.
BridgeConfig loadConfig(const std::string& path);
// `text` as a file named `origin` (tests, and loadConfig).
BridgeConfig parseConfig(const std::string& text, const std::string& origin);

} // namespace handd::dds
