// Joints, bones, sensors and objects as Foxglove scene primitives.
#include "clients/web/core/scene_update.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "handd/hands.hpp"

namespace handd::web {

namespace {

struct Rgba {
    double r, g, b, a;
};
constexpr Rgba kBone{0.85, 0.72, 0.6, 1.0};
constexpr Rgba kFree{0.55, 0.6, 0.65, 1.0};
constexpr Rgba kCorrection{1.0, 0.75, 0.1, 1.0};
constexpr Rgba kContact{0.9, 0.15, 0.1, 1.0};
constexpr Rgba kNormal{0.1, 0.4, 1.0, 1.0};
constexpr Rgba kObject{0.25, 0.55, 0.85, 0.9};
constexpr Rgba kGrasped{0.2, 0.8, 0.35, 0.9};

// The OpenXR hand joints' parents (XR_EXT_hand_tracking order: palm, wrist, then each
// finger from its metacarpal): the wrist has none.
int openXrParent(int joint) {
    if (joint == 1)
        return -1;
    if (joint == 0 || joint == 2 || joint == 6 || joint == 11 || joint == 16 || joint == 21)
        return 1;
    return joint - 1;
}

void setColor(foxglove::Color& c, const Rgba& v) {
    c.set_r(v.r);
    c.set_g(v.g);
    c.set_b(v.b);
    c.set_a(v.a);
}

void setVec(foxglove::Vector3& out, double x, double y, double z) {
    out.set_x(x);
    out.set_y(y);
    out.set_z(z);
}

void setPose(foxglove::Pose& out, const v1::Pose& pose) {
    setVec(*out.mutable_position(), pose.position().x(), pose.position().y(), pose.position().z());
    auto& q = *out.mutable_orientation();
    const auto& o = pose.orientation();
    const bool unset = o.w() == 0.0 && o.x() == 0.0 && o.y() == 0.0 && o.z() == 0.0;
    q.set_w(unset ? 1.0 : o.w());
    q.set_x(o.x());
    q.set_y(o.y());
    q.set_z(o.z());
}

// The rotation taking `from` (unit) onto `to` (unit), as x, y, z, w.
void rotationBetween(const double from[3], const double to[3], foxglove::Quaternion& q) {
    const double dot = from[0] * to[0] + from[1] * to[1] + from[2] * to[2];
    double x = from[1] * to[2] - from[2] * to[1];
    double y = from[2] * to[0] - from[0] * to[2];
    double z = from[0] * to[1] - from[1] * to[0];
    double w = 1.0 + dot;
    if (w < 1e-9) { // opposite: half a turn about any axis perpendicular to `from`
        x = -from[1];
        y = from[0];
        z = 0.0;
        w = 0.0;
        if (std::abs(x) + std::abs(y) < 1e-9)
            x = 1.0;
    }
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    q.set_x(x / n);
    q.set_y(y / n);
    q.set_z(z / n);
    q.set_w(w / n);
}

void addSphere(foxglove::SceneEntity& e, const v1::Vec3& at, double diameter, const Rgba& rgba) {
    auto& s = *e.add_spheres();
    setVec(*s.mutable_pose()->mutable_position(), at.x(), at.y(), at.z());
    s.mutable_pose()->mutable_orientation()->set_w(1.0);
    setVec(*s.mutable_size(), diameter, diameter, diameter);
    setColor(*s.mutable_color(), rgba);
}

void addCylinder(foxglove::SceneEntity& e, const v1::Vec3& a, const v1::Vec3& b, double diameter) {
    const double d[3] = {b.x() - a.x(), b.y() - a.y(), b.z() - a.z()};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (length < 1e-9)
        return;
    auto& c = *e.add_cylinders();
    setVec(*c.mutable_pose()->mutable_position(), 0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()),
           0.5 * (a.z() + b.z()));
    const double z[3] = {0.0, 0.0, 1.0};
    const double u[3] = {d[0] / length, d[1] / length, d[2] / length};
    rotationBetween(z, u, *c.mutable_pose()->mutable_orientation());
    setVec(*c.mutable_size(), diameter, diameter, length);
    c.set_bottom_scale(1.0);
    c.set_top_scale(1.0);
    setColor(*c.mutable_color(), kBone);
}

void addHand(const client::FrameHand& hand, const v1::HandModel& model, foxglove::SceneEntity& e) {
    const auto& joints = hand.openxrJoints();
    for (int j = 0; j < joints.size(); ++j) {
        const double r = joints[j].radius() > 0.0 ? joints[j].radius() : 0.006;
        addSphere(e, joints[j].pose().position(), 2.0 * r, kBone);
        const int parent = openXrParent(j);
        if (parent >= 0 && parent < joints.size())
            addCylinder(
                e, joints[parent].pose().position(), joints[j].pose().position(),
                1.4 * std::min(r, joints[parent].radius() > 0.0 ? joints[parent].radius() : r));
    }
    for (const auto& s : hand.sensors()) {
        double radius = 0.005;
        for (const auto& m : model.sensors())
            if (m.index() == s.index() && m.radius() > 0.0)
                radius = m.radius();
        const auto& at = s.has_displayed_centre() ? s.displayed_centre() : s.measured_centre();
        const Rgba& colour = s.state() == v1::SENSOR_STATE_CONTACT      ? kContact
                             : s.state() == v1::SENSOR_STATE_CORRECTION ? kCorrection
                                                                        : kFree;
        addSphere(e, at, 2.0 * radius, colour);
        const auto& n = s.normal();
        const double len = std::sqrt(n.x() * n.x() + n.y() * n.y() + n.z() * n.z());
        if (s.state() == v1::SENSOR_STATE_FREE || len < 1e-9)
            continue;
        auto& arrow = *e.add_arrows();
        setVec(*arrow.mutable_pose()->mutable_position(), at.x(), at.y(), at.z());
        const double x[3] = {1.0, 0.0, 0.0};
        const double u[3] = {n.x() / len, n.y() / len, n.z() / len};
        rotationBetween(x, u, *arrow.mutable_pose()->mutable_orientation());
        arrow.set_shaft_length(0.02);
        arrow.set_shaft_diameter(0.002);
        arrow.set_head_length(0.006);
        arrow.set_head_diameter(0.005);
        setColor(*arrow.mutable_color(), kNormal);
    }
}

void addObjects(const SceneShapes& shapes, const v1::Frame& frame, foxglove::SceneEntity& e) {
    for (const auto& object : frame.objects()) {
        const v1::Shape* shape = shapes.find(object.id());
        if (shape == nullptr)
            continue;
        const Rgba& colour = object.grasp() == v1::GRASP_STATE_SECURE_GRASP ? kGrasped : kObject;
        const auto& k = *shape;
        foxglove::Pose* pose = nullptr;
        foxglove::Vector3* size = nullptr;
        if (k.kind() == v1::SHAPE_KIND_SPHERE) {
            auto& s = *e.add_spheres();
            pose = s.mutable_pose();
            size = s.mutable_size();
            setVec(*size, 2 * k.radius(), 2 * k.radius(), 2 * k.radius());
            setColor(*s.mutable_color(), colour);
        } else if (k.kind() == v1::SHAPE_KIND_CYLINDER) {
            auto& c = *e.add_cylinders();
            pose = c.mutable_pose();
            size = c.mutable_size();
            setVec(*size, 2 * k.radius(), 2 * k.radius(), 2 * k.half_height());
            c.set_bottom_scale(1.0);
            c.set_top_scale(1.0);
            setColor(*c.mutable_color(), colour);
        } else if (k.kind() == v1::SHAPE_KIND_BOX) {
            auto& c = *e.add_cubes();
            pose = c.mutable_pose();
            size = c.mutable_size();
            setVec(*size, 2 * k.half_extents().x(), 2 * k.half_extents().y(),
                   2 * k.half_extents().z());
            setColor(*c.mutable_color(), colour);
        }
        if (pose != nullptr)
            setPose(*pose, object.world_from_object());
    }
}

void stamp(foxglove::SceneEntity& e, const v1::Frame& frame, const char* id) {
    e.set_id(id);
    e.set_frame_id("world");
    e.mutable_timestamp()->set_seconds(frame.tick_wall_ns() / 1000000000);
    e.mutable_timestamp()->set_nanos(static_cast<int>(frame.tick_wall_ns() % 1000000000));
}

} // namespace

void SceneShapes::assign(const v1::Scene& scene) {
    by_id_.clear();
    by_id_.reserve(static_cast<std::size_t>(scene.objects_size()));
    for (const auto& o : scene.objects())
        by_id_.emplace_back(o.id(), o.shape());
    std::stable_sort(by_id_.begin(), by_id_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
}

const v1::Shape* SceneShapes::find(int id) const {
    const auto after = std::upper_bound(by_id_.begin(), by_id_.end(), id,
                                        [](int i, const auto& entry) { return i < entry.first; });
    if (after == by_id_.begin() || std::prev(after)->first != id)
        return nullptr;
    return &std::prev(after)->second;
}

void buildSceneUpdate(const v1::Welcome& welcome, const SceneShapes& shapes, const v1::Frame& frame,
                      foxglove::SceneUpdate& out) {
    out.Clear();
    static const char* const kHandIds[client::kMaxHands] = {"hand0", "hand1"};
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        auto& e = *out.add_entities();
        stamp(e, frame, kHandIds[h]);
        addHand(client::frameHand(frame, h, welcome), client::handModel(welcome, h), e);
    }
    // A hand this frame lacks (handd restarted with one, or its second dropped) is deleted: an
    // entity stays drawn until replaced or deleted (its lifetime is 0). In every update, not
    // once: a viewer takes the newest update at its own rate and may never see a given one,
    // and a deletion of an entity it does not have is nothing to it. "objects" needs none: it
    // is always sent, every object of the scene in it, and replaces the last one whole.
    for (int h = std::max(hands, 0); h < client::kMaxHands; ++h) {
        auto& d = *out.add_deletions();
        d.set_type(foxglove::SceneEntityDeletion::MATCHING_ID);
        d.set_id(kHandIds[h]);
        d.mutable_timestamp()->set_seconds(frame.tick_wall_ns() / 1000000000);
        d.mutable_timestamp()->set_nanos(static_cast<int>(frame.tick_wall_ns() % 1000000000));
    }
    auto& objects = *out.add_entities();
    stamp(objects, frame, "objects");
    addObjects(shapes, frame, objects);
}

} // namespace handd::web
