// The Frame and SceneChanged emitters: every field in declaration order, as protobuf prints it.
#include "clients/handlog/json/frame_json.hpp"

#include <vector>

#include "clients/handlog/json/json_number.hpp"

namespace handd::handlog {

namespace {

using google::protobuf::Descriptor;
using google::protobuf::EnumDescriptor;
using google::protobuf::FieldDescriptor;

template <std::size_t N> void put(std::string& out, const char (&literal)[N]) {
    out.append(literal, N - 1);
}

// Enum value names by number, read once from the descriptor; numbers the .proto does not
// name print as integers, as the reflection printer does.
class EnumNames {
public:
    explicit EnumNames(const EnumDescriptor* d) {
        for (int i = 0; i < d->value_count(); ++i) {
            const auto* v = d->value(i);
            if (v->number() < 0 || v->number() > 255)
                continue;
            if (names_.size() <= static_cast<std::size_t>(v->number()))
                names_.resize(static_cast<std::size_t>(v->number()) + 1);
            names_[static_cast<std::size_t>(v->number())] = '"' + v->name() + '"';
        }
    }
    void append(int value, std::string& out) const {
        if (value >= 0 && static_cast<std::size_t>(value) < names_.size() &&
            !names_[static_cast<std::size_t>(value)].empty()) {
            out += names_[static_cast<std::size_t>(value)];
            return;
        }
        appendJsonInt(value, out);
    }

private:
    std::vector<std::string> names_;
};

struct Enums {
    EnumNames sensor_state{v1::SensorState_descriptor()};
    EnumNames transition{v1::Transition_descriptor()};
    EnumNames grasp{v1::GraspState_descriptor()};
    EnumNames objects_scope{v1::ObjectsScope_descriptor()};
    EnumNames side{v1::HandSide_descriptor()};
    EnumNames shape_kind{v1::ShapeKind_descriptor()};
};

const Enums& enums() {
    static const Enums e;
    return e;
}

void number(double v, std::string& out) {
    appendJsonDouble(v, out);
}

void vec3(const v1::Vec3& v, std::string& out) {
    put(out, "{\"x\":");
    number(v.x(), out);
    put(out, ",\"y\":");
    number(v.y(), out);
    put(out, ",\"z\":");
    number(v.z(), out);
    out += '}';
}

void quat(const v1::Quat& q, std::string& out) {
    put(out, "{\"w\":");
    number(q.w(), out);
    put(out, ",\"x\":");
    number(q.x(), out);
    put(out, ",\"y\":");
    number(q.y(), out);
    put(out, ",\"z\":");
    number(q.z(), out);
    out += '}';
}

// Pose has only message fields, so it is the one message that may print as "{}".
void pose(const v1::Pose& p, std::string& out) {
    out += '{';
    if (p.has_position()) {
        put(out, "\"position\":");
        vec3(p.position(), out);
    }
    if (p.has_orientation()) {
        if (p.has_position())
            out += ',';
        put(out, "\"orientation\":");
        quat(p.orientation(), out);
    }
    out += '}';
}

void timing(const v1::SampleTiming& t, std::string& out) {
    put(out, "{\"valid\":");
    if (t.valid())
        put(out, "true");
    else
        put(out, "false");
    put(out, ",\"sampleMonotonicNs\":");
    appendJsonQuotedInt(t.sample_monotonic_ns(), out);
    put(out, ",\"ageNs\":");
    appendJsonQuotedInt(t.age_ns(), out);
    put(out, ",\"stale\":");
    if (t.stale())
        put(out, "true");
    else
        put(out, "false");
    out += '}';
}

void doubles(const google::protobuf::RepeatedField<double>& values, std::string& out) {
    out += '[';
    for (int i = 0; i < values.size(); ++i) {
        if (i > 0)
            out += ',';
        number(values[i], out);
    }
    out += ']';
}

template <typename T, typename F>
void list(const google::protobuf::RepeatedPtrField<T>& items, std::string& out, F each) {
    out += '[';
    for (int i = 0; i < items.size(); ++i) {
        if (i > 0)
            out += ',';
        each(items[i], out);
    }
    out += ']';
}

void hand(const v1::HandState& h, std::string& out) {
    put(out, "{\"jointAngles\":");
    doubles(h.joint_angles(), out);
    if (h.has_world_from_wrist()) {
        put(out, ",\"worldFromWrist\":");
        pose(h.world_from_wrist(), out);
    }
    put(out, ",\"bones\":");
    list(h.bones(), out, pose);
    out += '}';
}

// A message field is printed only when present; `key` includes its leading comma.
template <std::size_t N>
void optionalVec3(bool has, const char (&key)[N], const v1::Vec3& v, std::string& out) {
    if (!has)
        return;
    out.append(key, N - 1);
    vec3(v, out);
}

void contact(const v1::SensorContact& c, std::string& out) {
    put(out, "{\"objectId\":");
    appendJsonInt(c.object_id(), out);
    put(out, ",\"state\":");
    enums().sensor_state.append(c.state(), out);
    put(out, ",\"transition\":");
    enums().transition.append(c.transition(), out);
    optionalVec3(c.has_corrected_centre(), ",\"correctedCentre\":", c.corrected_centre(), out);
    optionalVec3(c.has_normal(), ",\"normal\":", c.normal(), out);
    put(out, ",\"fc\":");
    number(c.fc(), out);
    put(out, ",\"fn\":");
    number(c.fn(), out);
    put(out, ",\"ftNorm\":");
    number(c.ft_norm(), out);
    put(out, ",\"ftReferenceNorm\":");
    number(c.ft_reference_norm(), out);
    put(out, ",\"mu\":");
    number(c.mu(), out);
    out += '}';
}

void sensor(const v1::SensorFrame& s, std::string& out) {
    put(out, "{\"index\":");
    appendJsonInt(s.index(), out);
    put(out, ",\"state\":");
    enums().sensor_state.append(s.state(), out);
    put(out, ",\"transition\":");
    enums().transition.append(s.transition(), out);
    put(out, ",\"objectId\":");
    appendJsonInt(s.object_id(), out);
    optionalVec3(s.has_measured_centre(), ",\"measuredCentre\":", s.measured_centre(), out);
    optionalVec3(s.has_corrected_centre(), ",\"correctedCentre\":", s.corrected_centre(), out);
    optionalVec3(s.has_displayed_centre(), ",\"displayedCentre\":", s.displayed_centre(), out);
    optionalVec3(s.has_normal(), ",\"normal\":", s.normal(), out);
    put(out, ",\"fc\":");
    number(s.fc(), out);
    put(out, ",\"fn\":");
    number(s.fn(), out);
    put(out, ",\"ftNorm\":");
    number(s.ft_norm(), out);
    optionalVec3(s.has_ft(), ",\"ft\":", s.ft(), out);
    put(out, ",\"mu\":");
    number(s.mu(), out);
    put(out, ",\"residualPenetration\":");
    number(s.residual_penetration(), out);
    if (s.limit_reached())
        put(out, ",\"limitReached\":true");
    else
        put(out, ",\"limitReached\":false");
    put(out, ",\"ftReferenceNorm\":");
    number(s.ft_reference_norm(), out);
    put(out, ",\"also\":");
    list(s.also(), out, contact);
    out += '}';
}

void object(const v1::ObjectFrame& o, std::string& out) {
    put(out, "{\"id\":");
    appendJsonInt(o.id(), out);
    if (o.has_world_from_object()) {
        put(out, ",\"worldFromObject\":");
        pose(o.world_from_object(), out);
    }
    optionalVec3(o.has_linear_increment(), ",\"linearIncrement\":", o.linear_increment(), out);
    optionalVec3(o.has_angular_increment(), ",\"angularIncrement\":", o.angular_increment(), out);
    put(out, ",\"grasp\":");
    enums().grasp.append(o.grasp(), out);
    put(out, ",\"hand\":");
    appendJsonInt(o.hand(), out);
    out += '}';
}

void joint(const v1::JointPose& j, std::string& out) {
    out += '{';
    if (j.has_pose()) {
        put(out, "\"pose\":");
        pose(j.pose(), out);
        out += ',';
    }
    put(out, "\"radius\":");
    number(j.radius(), out);
    out += '}';
}

void wrist(const v1::WristPoses& w, std::string& out) {
    out += '{';
    if (w.has_raw()) {
        put(out, "\"raw\":");
        pose(w.raw(), out);
        out += ',';
    }
    if (w.has_filtered()) {
        put(out, "\"filtered\":");
        pose(w.filtered(), out);
        out += ',';
    }
    if (w.filter_on())
        put(out, "\"filterOn\":true}");
    else
        put(out, "\"filterOn\":false}");
}

// Minor 9: one hand of Frame.hands.
void handFrame(const v1::HandFrame& h, std::string& out) {
    put(out, "{\"side\":");
    enums().side.append(h.side(), out);
    if (h.has_glove()) {
        put(out, ",\"glove\":");
        timing(h.glove(), out);
    }
    if (h.has_tracker()) {
        put(out, ",\"tracker\":");
        timing(h.tracker(), out);
    }
    if (h.has_measured()) {
        put(out, ",\"measured\":");
        hand(h.measured(), out);
    }
    if (h.has_corrected()) {
        put(out, ",\"corrected\":");
        hand(h.corrected(), out);
    }
    put(out, ",\"sensors\":");
    list(h.sensors(), out, sensor);
    put(out, ",\"openxrJoints\":");
    list(h.openxr_joints(), out, joint);
    if (h.has_wrist()) {
        put(out, ",\"wrist\":");
        wrist(h.wrist(), out);
    }
    out += '}';
}

// ---------------------------------------------------------------- the SceneChanged event

void shape(const v1::Shape& s, std::string& out) {
    put(out, "{\"kind\":");
    enums().shape_kind.append(s.kind(), out);
    put(out, ",\"radius\":");
    number(s.radius(), out);
    put(out, ",\"halfHeight\":");
    number(s.half_height(), out);
    optionalVec3(s.has_half_extents(), ",\"halfExtents\":", s.half_extents(), out);
    out += '}';
}

void sceneObject(const v1::Object& o, std::string& out) {
    put(out, "{\"id\":");
    appendJsonInt(o.id(), out);
    if (o.has_shape()) {
        put(out, ",\"shape\":");
        shape(o.shape(), out);
    }
    if (o.has_world_from_object()) {
        put(out, ",\"worldFromObject\":");
        pose(o.world_from_object(), out);
    }
    put(out, ",\"muMax\":");
    number(o.mu_max(), out);
    out += '}';
}

// ---------------------------------------------------------------- schema check

struct Field {
    int number;
    const char* json_name;
    FieldDescriptor::Type type;
    bool repeated;
    const Descriptor* message = nullptr;         // TYPE_MESSAGE
    const EnumDescriptor* enumeration = nullptr; // TYPE_ENUM
};

struct MessageSpec {
    const Descriptor* descriptor;
    std::vector<Field> fields;
};

std::vector<MessageSpec> expectedSchema() {
    using FD = FieldDescriptor;
    const auto vec = v1::Vec3::descriptor();
    const auto pose_d = v1::Pose::descriptor();
    return {
        {vec,
         {{1, "x", FD::TYPE_DOUBLE, false},
          {2, "y", FD::TYPE_DOUBLE, false},
          {3, "z", FD::TYPE_DOUBLE, false}}},
        {v1::Quat::descriptor(),
         {{1, "w", FD::TYPE_DOUBLE, false},
          {2, "x", FD::TYPE_DOUBLE, false},
          {3, "y", FD::TYPE_DOUBLE, false},
          {4, "z", FD::TYPE_DOUBLE, false}}},
        {pose_d,
         {{1, "position", FD::TYPE_MESSAGE, false, vec},
          {2, "orientation", FD::TYPE_MESSAGE, false, v1::Quat::descriptor()}}},
        {v1::SampleTiming::descriptor(),
         {{1, "valid", FD::TYPE_BOOL, false},
          {2, "sampleMonotonicNs", FD::TYPE_INT64, false},
          {3, "ageNs", FD::TYPE_INT64, false},
          {4, "stale", FD::TYPE_BOOL, false}}},
        {v1::HandState::descriptor(),
         {{1, "jointAngles", FD::TYPE_DOUBLE, true},
          {2, "worldFromWrist", FD::TYPE_MESSAGE, false, pose_d},
          {3, "bones", FD::TYPE_MESSAGE, true, pose_d}}},
        {v1::SensorFrame::descriptor(),
         {{1, "index", FD::TYPE_INT32, false},
          {2, "state", FD::TYPE_ENUM, false, nullptr, v1::SensorState_descriptor()},
          {3, "transition", FD::TYPE_ENUM, false, nullptr, v1::Transition_descriptor()},
          {4, "objectId", FD::TYPE_INT32, false},
          {5, "measuredCentre", FD::TYPE_MESSAGE, false, vec},
          {6, "correctedCentre", FD::TYPE_MESSAGE, false, vec},
          {7, "displayedCentre", FD::TYPE_MESSAGE, false, vec},
          {8, "normal", FD::TYPE_MESSAGE, false, vec},
          {9, "fc", FD::TYPE_DOUBLE, false},
          {10, "fn", FD::TYPE_DOUBLE, false},
          {11, "ftNorm", FD::TYPE_DOUBLE, false},
          {12, "ft", FD::TYPE_MESSAGE, false, vec},
          {13, "mu", FD::TYPE_DOUBLE, false},
          {14, "residualPenetration", FD::TYPE_DOUBLE, false},
          {15, "limitReached", FD::TYPE_BOOL, false},
          {16, "ftReferenceNorm", FD::TYPE_DOUBLE, false},
          {17, "also", FD::TYPE_MESSAGE, true, v1::SensorContact::descriptor()}}},
        {v1::SensorContact::descriptor(),
         {{1, "objectId", FD::TYPE_INT32, false},
          {2, "state", FD::TYPE_ENUM, false, nullptr, v1::SensorState_descriptor()},
          {3, "transition", FD::TYPE_ENUM, false, nullptr, v1::Transition_descriptor()},
          {4, "correctedCentre", FD::TYPE_MESSAGE, false, vec},
          {5, "normal", FD::TYPE_MESSAGE, false, vec},
          {6, "fc", FD::TYPE_DOUBLE, false},
          {7, "fn", FD::TYPE_DOUBLE, false},
          {8, "ftNorm", FD::TYPE_DOUBLE, false},
          {9, "ftReferenceNorm", FD::TYPE_DOUBLE, false},
          {10, "mu", FD::TYPE_DOUBLE, false}}},
        {v1::ObjectFrame::descriptor(),
         {{1, "id", FD::TYPE_INT32, false},
          {2, "worldFromObject", FD::TYPE_MESSAGE, false, pose_d},
          {3, "linearIncrement", FD::TYPE_MESSAGE, false, vec},
          {4, "angularIncrement", FD::TYPE_MESSAGE, false, vec},
          {5, "grasp", FD::TYPE_ENUM, false, nullptr, v1::GraspState_descriptor()},
          {6, "hand", FD::TYPE_UINT32, false}}},
        {v1::JointPose::descriptor(),
         {{1, "pose", FD::TYPE_MESSAGE, false, pose_d}, {2, "radius", FD::TYPE_DOUBLE, false}}},
        {v1::WristPoses::descriptor(),
         {{1, "raw", FD::TYPE_MESSAGE, false, pose_d},
          {2, "filtered", FD::TYPE_MESSAGE, false, pose_d},
          {3, "filterOn", FD::TYPE_BOOL, false}}},
        {v1::Frame::descriptor(),
         {{1, "seq", FD::TYPE_UINT64, false},
          {2, "tick", FD::TYPE_UINT64, false},
          {3, "timeS", FD::TYPE_DOUBLE, false},
          {4, "tickMonotonicNs", FD::TYPE_INT64, false},
          {5, "tickWallNs", FD::TYPE_INT64, false},
          {6, "glove", FD::TYPE_MESSAGE, false, v1::SampleTiming::descriptor()},
          {7, "tracker", FD::TYPE_MESSAGE, false, v1::SampleTiming::descriptor()},
          {8, "measured", FD::TYPE_MESSAGE, false, v1::HandState::descriptor()},
          {9, "corrected", FD::TYPE_MESSAGE, false, v1::HandState::descriptor()},
          {10, "sensors", FD::TYPE_MESSAGE, true, v1::SensorFrame::descriptor()},
          {11, "objects", FD::TYPE_MESSAGE, true, v1::ObjectFrame::descriptor()},
          {12, "openxrJoints", FD::TYPE_MESSAGE, true, v1::JointPose::descriptor()},
          {13, "wrist", FD::TYPE_MESSAGE, false, v1::WristPoses::descriptor()},
          {14, "objectsScope", FD::TYPE_ENUM, false, nullptr, v1::ObjectsScope_descriptor()},
          {15, "objectsBaseSeq", FD::TYPE_UINT64, false},
          {16, "hands", FD::TYPE_MESSAGE, true, v1::HandFrame::descriptor()}}},
        {v1::HandFrame::descriptor(),
         {{1, "side", FD::TYPE_ENUM, false, nullptr, v1::HandSide_descriptor()},
          {2, "glove", FD::TYPE_MESSAGE, false, v1::SampleTiming::descriptor()},
          {3, "tracker", FD::TYPE_MESSAGE, false, v1::SampleTiming::descriptor()},
          {4, "measured", FD::TYPE_MESSAGE, false, v1::HandState::descriptor()},
          {5, "corrected", FD::TYPE_MESSAGE, false, v1::HandState::descriptor()},
          {6, "sensors", FD::TYPE_MESSAGE, true, v1::SensorFrame::descriptor()},
          {7, "openxrJoints", FD::TYPE_MESSAGE, true, v1::JointPose::descriptor()},
          {8, "wrist", FD::TYPE_MESSAGE, false, v1::WristPoses::descriptor()}}},
    };
}

std::string fieldMismatch(const FieldDescriptor& f, const Field& want) {
    if (f.number() != want.number || f.json_name() != want.json_name)
        return "field " + f.full_name() + " is not " + want.json_name + " = " +
               std::to_string(want.number);
    if (f.type() != want.type || f.is_repeated() != want.repeated)
        return "field " + f.full_name() + " changed type";
    if (f.message_type() != want.message || f.enum_type() != want.enumeration)
        return "field " + f.full_name() + " changed its message or enum type";
    // A scalar with explicit presence (proto3 optional) or in a oneof would be omitted when
    // unset, which this emitter never does.
    if (!f.is_repeated() && f.type() != FieldDescriptor::TYPE_MESSAGE && f.has_presence())
        return "field " + f.full_name() + " has explicit presence";
    return {};
}

// What the SceneChanged emitter prints beyond the Frame's Vec3, Quat and Pose: the event's
// way from ServerMessage down to the scene's objects.
std::vector<MessageSpec> expectedEventSchema() {
    using FD = FieldDescriptor;
    const auto vec = v1::Vec3::descriptor();
    auto specs = expectedSchema();
    std::erase_if(specs, [](const MessageSpec& m) {
        return m.descriptor != v1::Vec3::descriptor() && m.descriptor != v1::Quat::descriptor() &&
               m.descriptor != v1::Pose::descriptor();
    });
    specs.push_back({v1::Shape::descriptor(),
                     {{1, "kind", FD::TYPE_ENUM, false, nullptr, v1::ShapeKind_descriptor()},
                      {2, "radius", FD::TYPE_DOUBLE, false},
                      {3, "halfHeight", FD::TYPE_DOUBLE, false},
                      {4, "halfExtents", FD::TYPE_MESSAGE, false, vec}}});
    specs.push_back({v1::Object::descriptor(),
                     {{1, "id", FD::TYPE_INT32, false},
                      {2, "shape", FD::TYPE_MESSAGE, false, v1::Shape::descriptor()},
                      {3, "worldFromObject", FD::TYPE_MESSAGE, false, v1::Pose::descriptor()},
                      {4, "muMax", FD::TYPE_DOUBLE, false}}});
    specs.push_back({v1::Scene::descriptor(),
                     {{1, "objects", FD::TYPE_MESSAGE, true, v1::Object::descriptor()}}});
    specs.push_back({v1::SceneChanged::descriptor(),
                     {{1, "scene", FD::TYPE_MESSAGE, false, v1::Scene::descriptor()},
                      {2, "firstSeq", FD::TYPE_UINT64, false}}});
    specs.push_back(
        {v1::Event::descriptor(),
         {{1, "monotonicNs", FD::TYPE_INT64, false},
          {2, "device", FD::TYPE_MESSAGE, false, v1::DeviceEvent::descriptor()},
          {3, "grasp", FD::TYPE_MESSAGE, false, v1::GraspEvent::descriptor()},
          {4, "framesDropped", FD::TYPE_MESSAGE, false, v1::FramesDropped::descriptor()},
          {5, "sceneChanged", FD::TYPE_MESSAGE, false, v1::SceneChanged::descriptor()}}});
    specs.push_back({v1::ServerMessage::descriptor(),
                     {{1, "welcome", FD::TYPE_MESSAGE, false, v1::Welcome::descriptor()},
                      {2, "frame", FD::TYPE_MESSAGE, false, v1::Frame::descriptor()},
                      {3, "event", FD::TYPE_MESSAGE, false, v1::Event::descriptor()},
                      {4, "controlReply", FD::TYPE_MESSAGE, false, v1::ControlReply::descriptor()},
                      {5, "pong", FD::TYPE_MESSAGE, false, v1::Pong::descriptor()},
                      {6, "goodbye", FD::TYPE_MESSAGE, false, v1::Goodbye::descriptor()}}});
    return specs;
}

std::string schemaMismatch(const std::vector<MessageSpec>& schema) {
    for (const auto& spec : schema) {
        const Descriptor* d = spec.descriptor;
        if (d->field_count() != static_cast<int>(spec.fields.size()))
            return d->full_name() + " has " + std::to_string(d->field_count()) +
                   " fields, the emitter knows " + std::to_string(spec.fields.size());
        for (int i = 0; i < d->field_count(); ++i)
            if (auto why = fieldMismatch(*d->field(i), spec.fields[static_cast<std::size_t>(i)]);
                !why.empty())
                return why;
    }
    return {};
}

} // namespace

bool frameJsonMatchesSchema(std::string* why) {
    static const std::string mismatch = schemaMismatch(expectedSchema());
    if (why != nullptr)
        *why = mismatch;
    return mismatch.empty();
}

void appendFrameJson(const v1::Frame& f, std::string& out) {
    put(out, "{\"seq\":");
    appendJsonQuotedUint(f.seq(), out);
    put(out, ",\"tick\":");
    appendJsonQuotedUint(f.tick(), out);
    put(out, ",\"timeS\":");
    number(f.time_s(), out);
    put(out, ",\"tickMonotonicNs\":");
    appendJsonQuotedInt(f.tick_monotonic_ns(), out);
    put(out, ",\"tickWallNs\":");
    appendJsonQuotedInt(f.tick_wall_ns(), out);
    if (f.has_glove()) {
        put(out, ",\"glove\":");
        timing(f.glove(), out);
    }
    if (f.has_tracker()) {
        put(out, ",\"tracker\":");
        timing(f.tracker(), out);
    }
    if (f.has_measured()) {
        put(out, ",\"measured\":");
        hand(f.measured(), out);
    }
    if (f.has_corrected()) {
        put(out, ",\"corrected\":");
        hand(f.corrected(), out);
    }
    put(out, ",\"sensors\":");
    list(f.sensors(), out, sensor);
    put(out, ",\"objects\":");
    list(f.objects(), out, object);
    put(out, ",\"openxrJoints\":");
    list(f.openxr_joints(), out, joint);
    if (f.has_wrist()) {
        put(out, ",\"wrist\":");
        wrist(f.wrist(), out);
    }
    put(out, ",\"objectsScope\":");
    enums().objects_scope.append(f.objects_scope(), out);
    put(out, ",\"objectsBaseSeq\":");
    appendJsonQuotedUint(f.objects_base_seq(), out);
    put(out, ",\"hands\":");
    list(f.hands(), out, handFrame);
    out += '}';
}

bool sceneChangedJsonMatchesSchema(std::string* why) {
    static const std::string mismatch = schemaMismatch(expectedEventSchema());
    if (why != nullptr)
        *why = mismatch;
    return mismatch.empty();
}

void appendSceneChangedJson(const v1::ServerMessage& m, std::string& out) {
    const v1::Event& e = m.event();
    const v1::SceneChanged& c = e.scene_changed();
    put(out, "{\"event\":{\"monotonicNs\":");
    appendJsonQuotedInt(e.monotonic_ns(), out);
    put(out, ",\"sceneChanged\":{");
    if (c.has_scene()) {
        put(out, "\"scene\":{\"objects\":");
        list(c.scene().objects(), out, sceneObject);
        put(out, "},");
    }
    put(out, "\"firstSeq\":");
    appendJsonQuotedUint(c.first_seq(), out);
    put(out, "}}}");
}

} // namespace handd::handlog
