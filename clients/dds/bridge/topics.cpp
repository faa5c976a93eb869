// The topic table and ROS 2's name mapping.
#include "clients/dds/bridge/topics.hpp"

namespace handd::dds {

namespace {

// ROS 2's profiles: SensorDataQoS (best effort, keep last 5) for the streams a viewer wants
// the newest of; tf as tf2_ros's broadcaster (reliable, keep last 100), since tf2_ros's
// listener asks for reliable and a best-effort writer would match none; transient local for
// the state a late subscriber must still get (as /tf_static and /robot_description are).
constexpr QosSpec kSensor{Reliability::BestEffort, Durability::Volatile, 5};
constexpr QosSpec kTf{Reliability::Reliable, Durability::Volatile, 100};
constexpr QosSpec kEvents{Reliability::Reliable, Durability::Volatile, 100};
constexpr QosSpec kLatched{Reliability::Reliable, Durability::TransientLocal, 1};

const std::array<TopicSpec, kTopicCount> kTable = {{
    {TopicId::JointStates, "joint_states", "joint_states", "sensor_msgs/msg/JointState",
     "sensor_msgs::msg::dds_::JointState_", kSensor, 100.0},
    {TopicId::JointStatesMeasured, "joint_states_measured", "joint_states_measured",
     "sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_", kSensor, 100.0},
    {TopicId::Tf, "tf", "/tf", "tf2_msgs/msg/TFMessage", "tf2_msgs::msg::dds_::TFMessage_", kTf,
     100.0},
    {TopicId::Markers, "markers", "markers", "visualization_msgs/msg/MarkerArray",
     "visualization_msgs::msg::dds_::MarkerArray_", kSensor, 30.0},
    {TopicId::Contacts, "contacts", "contacts", "handd_msgs/msg/ContactStates",
     "handd_msgs::msg::dds_::ContactStates_",
     QosSpec{Reliability::Reliable, Durability::Volatile, 10}, 100.0},
    {TopicId::GraspEvents, "grasp_events", "grasp_events", "handd_msgs/msg/GraspEvent",
     "handd_msgs::msg::dds_::GraspEvent_", kEvents, 0.0},
    {TopicId::Status, "status", "status", "handd_msgs/msg/Status", "handd_msgs::msg::dds_::Status_",
     kLatched, 1.0},
    {TopicId::Scene, "scene", "scene", "handd_msgs/msg/Scene", "handd_msgs::msg::dds_::Scene_",
     kLatched, 0.0},
}};

} // namespace

const std::array<TopicSpec, kTopicCount>& topicTable() {
    return kTable;
}

const TopicSpec& topicSpec(TopicId id) {
    return kTable[static_cast<std::size_t>(id)];
}

std::string ddsTopicName(std::string_view ns, std::string_view ros_name) {
    std::string name = "rt";
    if (!ros_name.starts_with('/')) {
        while (ns.starts_with('/'))
            ns.remove_prefix(1);
        while (ns.ends_with('/'))
            ns.remove_suffix(1);
        if (!ns.empty()) {
            name += '/';
            name += ns;
        }
        name += '/';
    }
    name += ros_name;
    return name;
}

} // namespace handd::dds
