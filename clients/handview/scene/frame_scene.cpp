// Frame -> FrameScene: bones as capsules or the OpenXR joints, sensor cubes by state, normals,
// objects from the Welcome's shapes at the frame's poses.
#include "clients/handview/scene/frame_scene.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace handd::view {

namespace {

constexpr int kBonesPerFinger = 4; // segments 0..2 at their proximal joint, then the tip
constexpr double kDefaultSensorRadius = 0.008;
constexpr double kCubeFromRadius = 0.8;    // cube half size per sensor radius
constexpr double kCapsuleFromRadius = 0.5; // bone radius per sensor radius: cubes stand out
constexpr double kNormalRadius = 0.0007;   // m: a line a few pixels wide
constexpr double kNearHand = 0.3;          // m: objects framed with the hand

// Sensor radius per (finger, segment) of the Welcome's hand, for the bone thickness.
struct HandSizes {
    std::map<std::pair<int, int>, double> radius; // (finger index, segment)
    std::vector<int> finger_of_part;              // HandPart -> finger index, -1 none
    std::map<int, const v1::SensorModel*> sensor; // by index

    explicit HandSizes(const v1::HandModel& hand)
        : finger_of_part(8, -1) {
        for (int f = 0; f < hand.fingers_size(); ++f) {
            const int part = hand.fingers(f).part();
            if (part >= 0 && part < static_cast<int>(finger_of_part.size()))
                finger_of_part[static_cast<std::size_t>(part)] = f;
        }
        for (const auto& s : hand.sensors()) {
            sensor[s.index()] = &s;
            const int f = fingerOf(s.part());
            if (f >= 0)
                radius[{f, s.segment()}] = s.radius();
        }
    }
    int fingerOf(int part) const {
        return part >= 0 && part < static_cast<int>(finger_of_part.size())
                   ? finger_of_part[static_cast<std::size_t>(part)]
                   : -1;
    }
    double boneRadius(int finger, int segment) const {
        const auto it = radius.find({finger, segment});
        const double r = it != radius.end() && it->second > 0.0 ? it->second : kDefaultSensorRadius;
        return kCapsuleFromRadius * r;
    }
};

void addCapsule(const Capsule& c, const Rgb& colour, std::vector<Solid>& out) {
    if (glm::length(c.b - c.a) > 1e-9)
        out.push_back({Mesh::Cylinder, cylinderBetween(c.a, c.b, c.radius), colour});
    out.push_back({Mesh::Sphere, sphereAt(c.a, c.radius), colour});
    out.push_back({Mesh::Sphere, sphereAt(c.b, c.radius), colour});
}

// Finger segments, and the palm as capsules from the wrist to each knuckle and across them.
std::vector<Capsule> boneCapsules(const v1::HandState& hand, const HandSizes& sizes) {
    std::vector<Capsule> out;
    const int fingers = hand.bones_size() / kBonesPerFinger;
    auto at = [&](int f, int k) { return toVec(hand.bones(f * kBonesPerFinger + k).position()); };
    for (int f = 0; f < fingers; ++f)
        for (int k = 0; k + 1 < kBonesPerFinger; ++k)
            out.push_back({at(f, k), at(f, k + 1), sizes.boneRadius(f, k)});
    if (hand.has_world_from_wrist() && fingers > 0) {
        const glm::dvec3 wrist = toVec(hand.world_from_wrist().position());
        const double palm = 0.8 * sizes.boneRadius(0, 0);
        for (int f = 0; f < fingers; ++f)
            out.push_back({wrist, at(f, 0), palm});
        for (int f = 1; f + 1 < fingers; ++f) // knuckles of the long fingers
            out.push_back({at(f, 0), at(f + 1, 0), palm});
    }
    return out;
}

// XR_HAND_JOINT_*_EXT order: palm, wrist, then thumb (4 joints) and four fingers (5 each).
int openXrParent(int joint) {
    if (joint <= 1)
        return -1;
    if (joint <= 5) // thumb metacarpal..tip
        return joint == 2 ? 1 : joint - 1;
    const int local = (joint - 6) % 5;
    return local == 0 ? 1 : joint - 1;
}

using Joints = google::protobuf::RepeatedPtrField<v1::JointPose>;
using Sensors = google::protobuf::RepeatedPtrField<v1::SensorFrame>;

// One hand of a frame: `hands[h]` of a minor-9 frame of two hands, else the top level.
struct HandParts {
    bool has_measured = false;
    const v1::HandState* measured = nullptr;
    bool has_corrected = false;
    const v1::HandState* corrected = nullptr;
    const Sensors* sensors = nullptr;
    const Joints* joints = nullptr;
};

constexpr int kMaxHands = 2; // a frame or Welcome listing more is drawn up to this many

template <class M> HandParts partsOf(const M& m) {
    return {m.has_measured(), &m.measured(), m.has_corrected(),
            &m.corrected(),   &m.sensors(),  &m.openxr_joints()};
}

std::vector<HandParts> handsOf(const v1::Frame& frame) {
    std::vector<HandParts> out;
    if (frame.hands_size() == 0)
        out.push_back(partsOf(frame));
    for (int h = 0; h < std::min(frame.hands_size(), kMaxHands); ++h)
        out.push_back(partsOf(frame.hands(h)));
    return out;
}

const v1::HandModel& handModel(const v1::Welcome& welcome, int h) {
    return h < std::min(welcome.hands_size(), kMaxHands) ? welcome.hands(h) : welcome.hand();
}

std::vector<Capsule> jointCapsules(const Joints& joints) {
    std::vector<Capsule> out;
    const int n = joints.size();
    for (int j = 0; j < n; ++j) {
        const auto& joint = joints[j];
        const glm::dvec3 p = toVec(joint.pose().position());
        const double r = joint.radius() > 0.0 ? joint.radius() : 0.004;
        out.push_back({p, p, r});
        const int parent = openXrParent(j);
        if (parent >= 0 && parent < n) {
            const auto& pj = joints[parent];
            const double link = 0.45 * std::min(r, pj.radius() > 0.0 ? pj.radius() : r);
            out.push_back({toVec(pj.pose().position()), p, link});
        }
    }
    return out;
}

glm::dmat3 cubeAxes(const v1::SensorModel* model, const HandParts& parts, const HandSizes& sizes) {
    if (model == nullptr || !parts.has_corrected)
        return glm::dmat3(1.0);
    const auto& hand = *parts.corrected;
    const int f = sizes.fingerOf(model->part());
    if (f >= 0) {
        const int bone = f * kBonesPerFinger + std::clamp(model->segment(), 0, 2);
        if (bone < hand.bones_size())
            return glm::mat3_cast(toQuat(hand.bones(bone).orientation()));
    }
    return glm::mat3_cast(toQuat(hand.world_from_wrist().orientation()));
}

void addSensors(int hand, const HandParts& parts, const HandSizes& sizes,
                const SceneOptions& options, FrameScene& scene) {
    for (const auto& s : *parts.sensors) {
        SensorMark m;
        m.hand = hand;
        m.index = s.index();
        m.state = s.state();
        m.centre = toVec(s.has_displayed_centre()   ? s.displayed_centre()
                         : s.has_corrected_centre() ? s.corrected_centre()
                                                    : s.measured_centre());
        const auto model = sizes.sensor.find(s.index());
        const v1::SensorModel* sm = model == sizes.sensor.end() ? nullptr : model->second;
        const double radius =
            sm != nullptr && sm->radius() > 0.0 ? sm->radius() : kDefaultSensorRadius;
        m.half_size = kCubeFromRadius * radius;
        m.world_from_cube = cubeAxes(sm, parts, sizes);
        m.colour = stateColour(s.state());
        const glm::dvec3 n = toVec(s.normal());
        m.touching = s.state() != v1::SENSOR_STATE_FREE && glm::length(n) > 1e-9;
        m.normal = m.touching ? glm::normalize(n) : glm::dvec3(0.0);
        glm::dmat4 cube(m.world_from_cube * m.half_size);
        cube[3] = glm::dvec4(m.centre, 1.0);
        scene.sensors.push_back({Mesh::Cube, cube, m.colour});
        if (options.normals && m.touching)
            scene.normals.push_back(
                {Mesh::Cylinder,
                 cylinderBetween(m.centre, m.centre + options.normal_length * m.normal,
                                 kNormalRadius),
                 kNormal});
        scene.sensor_marks.push_back(m);
    }
}

void addObjects(const v1::Welcome& welcome, const v1::Frame& frame, FrameScene& scene) {
    std::map<int, const v1::Shape*> shapes;
    for (const auto& o : welcome.scene().objects())
        shapes[o.id()] = &o.shape();
    for (const auto& o : frame.objects()) {
        ObjectMark m;
        m.id = o.id();
        m.world_from_object = toMat(o.world_from_object());
        m.grasp = o.grasp();
        const auto it = shapes.find(o.id());
        if (it == shapes.end()) {
            scene.unknown_objects.push_back(o.id());
        } else {
            m.shape = *it->second;
            const auto& s = m.shape;
            switch (s.kind()) {
            case v1::SHAPE_KIND_SPHERE:
                scene.objects.push_back({Mesh::Sphere,
                                         glm::scale(m.world_from_object, glm::dvec3(s.radius())),
                                         kObject});
                break;
            case v1::SHAPE_KIND_CYLINDER:
                scene.objects.push_back(
                    {Mesh::Cylinder,
                     glm::scale(m.world_from_object,
                                glm::dvec3(s.radius(), s.radius(), s.half_height())),
                     kObject});
                break;
            case v1::SHAPE_KIND_BOX:
                scene.objects.push_back({Mesh::Cube,
                                         glm::scale(m.world_from_object, toVec(s.half_extents())),
                                         kObject});
                break;
            default:
                break;
            }
        }
        scene.object_marks.push_back(m);
    }
}

// The hand's bounding box, grown by the objects near it.
void frameTheScene(FrameScene& scene) {
    glm::dvec3 lo(1e300), hi(-1e300);
    bool any = false;
    auto grow = [&](const glm::dvec3& p, double r) {
        lo = glm::min(lo, p - r);
        hi = glm::max(hi, p + r);
        any = true;
    };
    for (const auto& c : scene.hand_capsules) {
        grow(c.a, c.radius);
        grow(c.b, c.radius);
    }
    for (const auto& s : scene.sensor_marks)
        grow(s.centre, s.half_size);
    const glm::dvec3 hand_centre = any ? (lo + hi) * 0.5 : glm::dvec3(0.0);
    for (const auto& o : scene.object_marks) {
        const glm::dvec3 p(o.world_from_object[3]);
        const double r = std::max(
            {o.shape.radius(), o.shape.half_height(), glm::length(toVec(o.shape.half_extents()))});
        if (!any || glm::length(p - hand_centre) < kNearHand)
            grow(p, r);
    }
    if (!any)
        return;
    scene.centre = (lo + hi) * 0.5;
    scene.radius = std::max(0.5 * glm::length(hi - lo), 0.02);
}

} // namespace

glm::dvec3 toVec(const v1::Vec3& v) {
    return {v.x(), v.y(), v.z()};
}

glm::dquat toQuat(const v1::Quat& q) {
    const glm::dquat r(q.w(), q.x(), q.y(), q.z());
    const double n = glm::length(r);
    return n > 1e-12 ? r / n : glm::dquat(1.0, 0.0, 0.0, 0.0);
}

glm::dmat4 toMat(const v1::Pose& pose) {
    glm::dmat4 m = glm::mat4_cast(toQuat(pose.orientation()));
    m[3] = glm::dvec4(toVec(pose.position()), 1.0);
    return m;
}

glm::dmat4 cylinderBetween(const glm::dvec3& a, const glm::dvec3& b, double radius) {
    const glm::dvec3 d = b - a;
    const double length = glm::length(d);
    const glm::dvec3 z = length > 1e-12 ? d / length : glm::dvec3(0.0, 0.0, 1.0);
    const glm::dvec3 helper = std::abs(z.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 x = glm::normalize(glm::cross(helper, z));
    const glm::dvec3 y = glm::cross(z, x);
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(x * radius, 0.0);
    m[1] = glm::dvec4(y * radius, 0.0);
    m[2] = glm::dvec4(z * (0.5 * length), 0.0);
    m[3] = glm::dvec4((a + b) * 0.5, 1.0);
    return m;
}

glm::dmat4 sphereAt(const glm::dvec3& centre, double radius) {
    glm::dmat4 m(radius);
    m[3] = glm::dvec4(centre, 1.0);
    return m;
}

FrameScene buildScene(const v1::Welcome& welcome, const v1::Frame& frame,
                      const SceneOptions& options) {
    FrameScene scene;
    // Every hand alike, hand 0 first: its bones (or joints), its ghost, its sensors.
    const std::vector<HandParts> hands = handsOf(frame);
    for (std::size_t h = 0; h < hands.size(); ++h) {
        const HandParts& parts = hands[h];
        const HandSizes sizes(handModel(welcome, static_cast<int>(h)));
        std::vector<Capsule> capsules;
        if (options.style == HandStyle::OpenXrJoints && !parts.joints->empty())
            capsules = jointCapsules(*parts.joints);
        else if (parts.has_corrected)
            capsules = boneCapsules(*parts.corrected, sizes);
        for (const auto& c : capsules)
            addCapsule(c, kBone, scene.hand);
        scene.hand_capsules.insert(scene.hand_capsules.end(), capsules.begin(), capsules.end());
        if (options.ghost && parts.has_measured)
            for (const auto& c : boneCapsules(*parts.measured, sizes))
                addCapsule(c, kGhost, scene.ghost);
        addSensors(static_cast<int>(h), parts, sizes, options, scene);
    }
    addObjects(welcome, frame, scene);
    frameTheScene(scene);
    return scene;
}

} // namespace handd::view
