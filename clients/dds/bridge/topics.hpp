// The topics handd-dds publishes: ROS 2 name, DDS type name and QoS of each (docs/dds.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace handd::dds {

enum class TopicId : std::size_t {
    JointStates,
    JointStatesMeasured,
    Tf,
    Markers,
    Contacts,
    GraspEvents,
    Status,
    Scene,
};
inline constexpr std::size_t kTopicCount = 8;

enum class Reliability { BestEffort, Reliable };
enum class Durability { Volatile, TransientLocal };

struct QosSpec {
    Reliability reliability = Reliability::Reliable;
    Durability durability = Durability::Volatile;
    std::int32_t depth = 10; // KEEP_LAST depth
};

// One row of the table: what a topic is unless the config file says otherwise.
struct TopicSpec {
    TopicId id;
    std::string_view key;      // its [topics.<key>] table in handd-dds.toml
    std::string_view ros_name; // relative to the namespace unless it starts with '/'
    std::string_view ros_type; // pkg/msg/Type, as `ros2 topic list -t` shows it
    std::string_view dds_type; // pkg::msg::dds_::Type_, as rmw_cyclonedds names it
    QosSpec qos;
    double rate_hz; // 0: every tick; event topics ignore it
};

const std::array<TopicSpec, kTopicCount>& topicTable();
const TopicSpec& topicSpec(TopicId id);

// The DDS topic of a ROS name as rmw_cyclonedds maps it: "rt" + the fully qualified name,
// a relative name under "/<ns>" ("joint_states" in "handd": "rt/handd/joint_states", "/tf":
// "rt/tf"). An empty namespace puts relative names at the root.
std::string ddsTopicName(std::string_view ns, std::string_view ros_name);

} // namespace handd::dds
