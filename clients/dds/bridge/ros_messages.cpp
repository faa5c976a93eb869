// The ROS message types of a frame: joint states, TF and markers.
#include <algorithm>
#include <cmath>

#include "clients/dds/bridge/messages.hpp"
#include "handd/hands.hpp"

namespace handd::dds {

namespace {

char* emptyText() {
    static char empty[1] = {'\0'};
    return empty;
}

std_msgs_msg_dds__Header_ header(const v1::Frame& frame, const Names& names) {
    return {rosTime(frame.tick_wall_ns()), cText(names.world())};
}

geometry_msgs_msg_dds__Pose_ rosPose(const v1::Pose& pose) {
    const v1::Vec3& p = pose.position();
    const v1::Quat& q = pose.orientation();
    return {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

geometry_msgs_msg_dds__Transform_ rosTransform(const v1::Pose& pose) {
    const v1::Vec3& p = pose.position();
    const v1::Quat& q = pose.orientation();
    return {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

// Marker type and action values of visualization_msgs/Marker.
constexpr std::int32_t kCube = 1, kSphere = 2, kCylinder = 3, kLineList = 5;
constexpr std::int32_t kAdd = 0, kDeleteAll = 3;

} // namespace

builtin_interfaces_msg_dds__Time_ rosTime(std::int64_t wall_ns) {
    constexpr std::int64_t kNs = 1'000'000'000;
    std::int64_t sec = wall_ns / kNs;
    std::int64_t nsec = wall_ns % kNs;
    if (nsec < 0) {
        nsec += kNs;
        --sec;
    }
    return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nsec)};
}

std_msgs_msg_dds__ColorRGBA_ sensorColour(v1::SensorState state) {
    switch (state) {
    case v1::SENSOR_STATE_CONTACT:
        return {0.9F, 0.1F, 0.1F, 1.0F};
    case v1::SENSOR_STATE_CORRECTION:
        return {1.0F, 0.8F, 0.0F, 1.0F};
    default:
        return {0.2F, 0.7F, 0.3F, 1.0F};
    }
}

std_msgs_msg_dds__ColorRGBA_ objectColour(v1::GraspState grasp) {
    switch (grasp) {
    case v1::GRASP_STATE_SECURE_GRASP:
        return {0.9F, 0.3F, 0.1F, 0.8F};
    case v1::GRASP_STATE_GRASPING:
        return {0.9F, 0.7F, 0.2F, 0.8F};
    default:
        return {0.4F, 0.5F, 0.8F, 0.8F};
    }
}

bool JointStateBuilder::fill(const v1::Frame& frame, const v1::Welcome& welcome, const Names& names,
                             bool measured) {
    names_.clear();
    position_.clear();
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        const client::FrameHand hand = client::frameHand(frame, h, welcome);
        if (measured ? !hand.hasMeasured() : !hand.hasCorrected())
            continue;
        const v1::HandState& state = measured ? hand.measured() : hand.corrected();
        const int side = sideIndex(hand.side());
        const int n = std::min(state.joint_angles_size(), kJoints);
        for (int j = 0; j < n; ++j) {
            names_.push_back(cText(names.joint(side, j)));
            position_.push_back(state.joint_angles(j));
        }
    }
    if (names_.empty())
        return false;
    msg_.header_ = header(frame, names);
    msg_.name_ = {static_cast<std::uint32_t>(names_.size()),
                  static_cast<std::uint32_t>(names_.size()), names_.data(), false};
    msg_.position_ = {static_cast<std::uint32_t>(position_.size()),
                      static_cast<std::uint32_t>(position_.size()), position_.data(), false};
    msg_.velocity_ = {0, 0, nullptr, false};
    msg_.effort_ = {0, 0, nullptr, false};
    return true;
}

bool TfBuilder::fill(const v1::Frame& frame, const v1::Welcome& welcome, Names& names,
                     const ObjectPick& objects) {
    transforms_.clear();
    const std_msgs_msg_dds__Header_ head = header(frame, names);
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        const client::FrameHand hand = client::frameHand(frame, h, welcome);
        const int side = sideIndex(hand.side());
        const v1::HandState* state = hand.hasCorrected()  ? &hand.corrected()
                                     : hand.hasMeasured() ? &hand.measured()
                                                          : nullptr;
        if (state != nullptr && state->has_world_from_wrist()) {
            transforms_.push_back(
                {head, cText(names.wrist(side)), rosTransform(state->world_from_wrist())});
        }
        const int n = std::min(hand.openxrJoints().size(), kOpenXrJoints);
        for (int k = 0; k < n; ++k) {
            transforms_.push_back({head, cText(names.openxr(side, k)),
                                   rosTransform(hand.openxrJoints().Get(k).pose())});
        }
    }
    if (objects.scene != nullptr && objects.positions != nullptr) {
        for (const int i : *objects.positions) {
            const v1::ObjectFrame& object = objects.scene->Get(i);
            transforms_.push_back(
                {head, cText(names.object(object.id())), rosTransform(object.world_from_object())});
        }
    }
    if (transforms_.empty())
        return false;
    msg_.transforms_ = {static_cast<std::uint32_t>(transforms_.size()),
                        static_cast<std::uint32_t>(transforms_.size()), transforms_.data(), false};
    return true;
}

visualization_msgs_msg_dds__Marker_& MarkerBuilder::add(const v1::Frame& frame,
                                                        const Names& names) {
    visualization_msgs_msg_dds__Marker_& m = markers_.emplace_back();
    m = {};
    m.header_ = header(frame, names);
    m.ns_ = emptyText();
    m.action_ = kAdd;
    m.pose_.orientation_.w_ = 1.0;
    m.texture_resource_ = emptyText();
    m.texture_.header_.frame_id_ = emptyText();
    m.texture_.format_ = emptyText();
    m.text_ = emptyText();
    m.mesh_resource_ = emptyText();
    m.mesh_file_.filename_ = emptyText();
    return m;
}

bool MarkerBuilder::fill(const v1::Frame& frame, const DaemonView& daemon, Names& names,
                         const ObjectPick& objects) {
    markers_.clear();
    if (clear_objects_) {
        visualization_msgs_msg_dds__Marker_& m = add(frame, names);
        m.ns_ = cText(names.objectsNs());
        m.action_ = kDeleteAll;
        clear_objects_ = false;
    }
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        const client::FrameHand hand = client::frameHand(frame, h, daemon.welcomeMessage());
        const int side = sideIndex(hand.side());
        const v1::HandState* state = hand.hasCorrected()  ? &hand.corrected()
                                     : hand.hasMeasured() ? &hand.measured()
                                                          : nullptr;
        // Bones: per finger the wrist to its base, then base to each joint and the tip.
        std::vector<geometry_msgs_msg_dds__Point_>& points = bone_points_[side];
        points.clear();
        if (state != nullptr && state->bones_size() == kJoints) {
            const v1::Vec3& w = state->world_from_wrist().position();
            for (int f = 0; f < 5; ++f) {
                geometry_msgs_msg_dds__Point_ from{w.x(), w.y(), w.z()};
                for (int b = 0; b < 4; ++b) {
                    const v1::Vec3& p = state->bones(f * 4 + b).position();
                    const geometry_msgs_msg_dds__Point_ to{p.x(), p.y(), p.z()};
                    points.push_back(from);
                    points.push_back(to);
                    from = to;
                }
            }
        }
        // Sensors: one sphere each (their radii differ), at the displayed centre.
        const int sensors = std::min(hand.sensors().size(), kMaxSensors);
        for (int i = 0; i < sensors; ++i) {
            const v1::SensorFrame& sensor = hand.sensors().Get(i);
            visualization_msgs_msg_dds__Marker_& m = add(frame, names);
            m.ns_ = cText(names.sensorsNs(side));
            m.id_ = sensor.index();
            m.type_ = kSphere;
            const v1::Vec3& c = sensor.displayed_centre();
            m.pose_.position_ = {c.x(), c.y(), c.z()};
            const double d = 2.0 * daemon.sensorRadius(h, sensor.index());
            m.scale_ = {d, d, d};
            m.color_ = sensorColour(sensor.state());
        }
    }
    // The line lists after the sensors: their points' storage is final now.
    for (int side = 0; side < kSides; ++side) {
        std::vector<geometry_msgs_msg_dds__Point_>& points = bone_points_[side];
        if (points.empty())
            continue;
        visualization_msgs_msg_dds__Marker_& m = add(frame, names);
        m.ns_ = cText(names.bonesNs(side));
        m.type_ = kLineList;
        m.scale_ = {0.004, 0.0, 0.0}; // line width
        m.color_ = {0.85F, 0.75F, 0.65F, 1.0F};
        m.points_ = {static_cast<std::uint32_t>(points.size()),
                     static_cast<std::uint32_t>(points.size()), points.data(), false};
    }
    const std::vector<int> none;
    const std::vector<int>& picked = objects.positions != nullptr ? *objects.positions : none;
    for (const int i : picked) {
        const v1::ObjectFrame& object = objects.scene->Get(i);
        const v1::Object* model = daemon.object(object.id());
        if (model == nullptr)
            continue;
        visualization_msgs_msg_dds__Marker_& m = add(frame, names);
        m.ns_ = cText(names.objectsNs());
        m.id_ = object.id();
        const v1::Shape& shape = model->shape();
        switch (shape.kind()) {
        case v1::SHAPE_KIND_SPHERE:
            m.type_ = kSphere;
            m.scale_ = {2 * shape.radius(), 2 * shape.radius(), 2 * shape.radius()};
            break;
        case v1::SHAPE_KIND_CYLINDER: // both axes along local z
            m.type_ = kCylinder;
            m.scale_ = {2 * shape.radius(), 2 * shape.radius(), 2 * shape.half_height()};
            break;
        default:
            m.type_ = kCube;
            m.scale_ = {2 * shape.half_extents().x(), 2 * shape.half_extents().y(),
                        2 * shape.half_extents().z()};
            break;
        }
        m.pose_ = rosPose(object.world_from_object());
        m.color_ = objectColour(object.grasp());
    }
    if (markers_.empty())
        return false;
    msg_.markers_ = {static_cast<std::uint32_t>(markers_.size()),
                     static_cast<std::uint32_t>(markers_.size()), markers_.data(), false};
    return true;
}

} // namespace handd::dds
