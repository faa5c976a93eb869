// A frame as the DDS samples of each topic: the generated C types, filled in place. Each
// builder owns the storage its sample points into, reused from tick to tick.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <handd_msgs/msg/ContactStates.h>
#include <handd_msgs/msg/GraspEvent.h>
#include <handd_msgs/msg/Scene.h>
#include <handd_msgs/msg/Status.h>
#include <sensor_msgs/msg/JointState.h>
#include <tf2_msgs/msg/TFMessage.h>
#include <visualization_msgs/msg/MarkerArray.h>

#include "clients/dds/bridge/daemon_view.hpp"
#include "clients/dds/bridge/names.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::dds {

// A string the sample points to (Cyclone's C types hold char*, and only read it).
inline char* cText(const std::string& s) {
    return const_cast<char*>(s.c_str());
}

// ns since the Unix epoch as builtin_interfaces/Time (nanosec in [0, 1e9)).
builtin_interfaces_msg_dds__Time_ rosTime(std::int64_t wall_ns);

// Marker colours by sensor state and grasp state (RGBA, 0..1); docs/dds.md lists them.
std_msgs_msg_dds__ColorRGBA_ sensorColour(v1::SensorState state);
std_msgs_msg_dds__ColorRGBA_ objectColour(v1::GraspState grasp);

// sensor_msgs/JointState: every hand's 20 joint angles, corrected or measured, named.
class JointStateBuilder {
public:
    // false: the frame carries no angles of that kind.
    bool fill(const v1::Frame& frame, const v1::Welcome& welcome, const Names& names,
              bool measured);
    const sensor_msgs_msg_dds__JointState_& sample() const { return msg_; }

private:
    sensor_msgs_msg_dds__JointState_ msg_{};
    std::vector<char*> names_;
    std::vector<double> position_;
};

// The objects of the kept scene (KeptScene::objects()) a sample carries, by position
// (ObjectSchedule::take()).
struct ObjectPick {
    const google::protobuf::RepeatedPtrField<v1::ObjectFrame>* scene = nullptr;
    const std::vector<int>* positions = nullptr;
};

// tf2_msgs/TFMessage: each hand's wrist and OpenXR joints, the objects picked, under the world.
class TfBuilder {
public:
    bool fill(const v1::Frame& frame, const v1::Welcome& welcome, Names& names,
              const ObjectPick& objects);
    const tf2_msgs_msg_dds__TFMessage_& sample() const { return msg_; }

private:
    tf2_msgs_msg_dds__TFMessage_ msg_{};
    std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms_;
};

// visualization_msgs/MarkerArray: bones (a line list per hand), sensors (a sphere each,
// coloured by state), the objects picked (by shape, coloured by grasp state).
class MarkerBuilder {
public:
    bool fill(const v1::Frame& frame, const DaemonView& daemon, Names& names,
              const ObjectPick& objects);
    // The next sample starts by deleting every marker of the objects' namespace (the scene
    // was replaced, and objects it lost must go).
    void sceneReplaced() { clear_objects_ = true; }
    const visualization_msgs_msg_dds__MarkerArray_& sample() const { return msg_; }

private:
    visualization_msgs_msg_dds__Marker_& add(const v1::Frame& frame, const Names& names);

    visualization_msgs_msg_dds__MarkerArray_ msg_{};
    std::vector<visualization_msgs_msg_dds__Marker_> markers_;
    std::array<std::vector<geometry_msgs_msg_dds__Point_>, kSides> bone_points_;
    bool clear_objects_ = true;
};

// handd_msgs/ContactStates: per hand the sensors' contacts and sample times; the grasp states
// of the objects held and of those just released (GraspSet::take()).
class ContactBuilder {
public:
    bool fill(const v1::Frame& frame, const DaemonView& daemon, const Names& names,
              const std::vector<handd_msgs_msg_dds__ObjectGrasp_>& objects);
    const handd_msgs_msg_dds__ContactStates_& sample() const { return msg_; }

private:
    handd_msgs_msg_dds__ContactStates_ msg_{};
    std::vector<handd_msgs_msg_dds__HandContacts_> hands_;
    std::array<std::vector<handd_msgs_msg_dds__SensorContact_>, kSides> sensors_;
};

// handd_msgs/Status: the connection, the loop and every device. `silent`: the session's
// daemon has sent nothing for longer than the bound (docs/dds.md): daemon_connected false.
class StatusBuilder {
public:
    void fill(const DaemonView& daemon, const Names& names, std::int64_t now_wall_ns,
              std::uint64_t reconnects, std::uint64_t frames_dropped, bool silent = false);
    const handd_msgs_msg_dds__Status_& sample() const { return msg_; }

private:
    handd_msgs_msg_dds__Status_ msg_{};
    std::vector<handd_msgs_msg_dds__DeviceHealth_> devices_;
};

// handd_msgs/Scene: the objects' shapes, friction and initial poses.
class SceneBuilder {
public:
    void fill(const DaemonView& daemon, const Names& names, std::int64_t now_wall_ns);
    const handd_msgs_msg_dds__Scene_& sample() const { return msg_; }

private:
    handd_msgs_msg_dds__Scene_ msg_{};
    std::vector<handd_msgs_msg_dds__SceneObject_> objects_;
};

// handd_msgs/GraspEvent, stamped with the event's time on the realtime clock.
handd_msgs_msg_dds__GraspEvent_ graspEventSample(const v1::Event& event, const DaemonView& daemon,
                                                 const Names& names);

} // namespace handd::dds
