// copyObject(): ObjectFrame, Pose, Vec3 and Quat set field by field, presence as CopyFrom.
#include "clients/lib/object_copy.hpp"

#include <string>
#include <vector>

namespace handd::client {

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

struct Field {
    const char* name;
    int number;
    FieldDescriptor::Type type;
};

bool hasExactly(const Descriptor* d, const std::vector<Field>& fields) {
    if (d->field_count() != static_cast<int>(fields.size()) || d->oneof_decl_count() != 0)
        return false;
    for (const Field& f : fields) {
        const FieldDescriptor* fd = d->FindFieldByNumber(f.number);
        if (fd == nullptr || fd->name() != f.name || fd->type() != f.type || fd->is_repeated() ||
            fd->has_presence() != (f.type == FieldDescriptor::TYPE_MESSAGE))
            return false;
    }
    return true;
}

bool schemaKnown() {
    using T = FieldDescriptor;
    const auto* vec3 = v1::Vec3::descriptor();
    const auto* quat = v1::Quat::descriptor();
    const auto* pose = v1::Pose::descriptor();
    const auto* object = v1::ObjectFrame::descriptor();
    return hasExactly(
               vec3,
               {{"x", 1, T::TYPE_DOUBLE}, {"y", 2, T::TYPE_DOUBLE}, {"z", 3, T::TYPE_DOUBLE}}) &&
           hasExactly(quat, {{"w", 1, T::TYPE_DOUBLE},
                             {"x", 2, T::TYPE_DOUBLE},
                             {"y", 3, T::TYPE_DOUBLE},
                             {"z", 4, T::TYPE_DOUBLE}}) &&
           hasExactly(pose,
                      {{"position", 1, T::TYPE_MESSAGE}, {"orientation", 2, T::TYPE_MESSAGE}}) &&
           pose->field(0)->message_type() == vec3 && pose->field(1)->message_type() == quat &&
           hasExactly(object, {{"id", 1, T::TYPE_INT32},
                               {"world_from_object", 2, T::TYPE_MESSAGE},
                               {"linear_increment", 3, T::TYPE_MESSAGE},
                               {"angular_increment", 4, T::TYPE_MESSAGE},
                               {"grasp", 5, T::TYPE_ENUM},
                               {"hand", 6, T::TYPE_UINT32}}) &&
           object->FindFieldByNumber(2)->message_type() == pose &&
           object->FindFieldByNumber(3)->message_type() == vec3 &&
           object->FindFieldByNumber(4)->message_type() == vec3;
}

// No unknown fields. This protobuf generates no accessor of its own for them, and a message's
// GetReflection() looks its descriptors up each call (a once-flag and thread-local reads: it
// cost more than the copy): the type's reflection is taken once.
template <typename M> bool plain(const M& m) {
    static const google::protobuf::Reflection* const reflection = M::GetReflection();
    return reflection->GetUnknownFields(m).empty();
}

// False on an unknown field of `to`, or of `from` when kChecked (else the caller knows it has
// none): CopyFrom must take it.
template <bool kChecked, typename M> bool known(const M& from, const M& to) {
    return (!kChecked || plain(from)) && plain(to);
}

template <bool kChecked> bool copyVec3(const v1::Vec3& from, v1::Vec3& to) {
    if (!known<kChecked>(from, to))
        return false;
    to.set_x(from.x());
    to.set_y(from.y());
    to.set_z(from.z());
    return true;
}

template <bool kChecked> bool copyQuat(const v1::Quat& from, v1::Quat& to) {
    if (!known<kChecked>(from, to))
        return false;
    to.set_w(from.w());
    to.set_x(from.x());
    to.set_y(from.y());
    to.set_z(from.z());
    return true;
}

template <bool kChecked> bool copyPose(const v1::Pose& from, v1::Pose& to) {
    if (!known<kChecked>(from, to))
        return false;
    if (from.has_position()) {
        if (!copyVec3<kChecked>(from.position(), *to.mutable_position()))
            return false;
    } else {
        to.clear_position();
    }
    if (from.has_orientation())
        return copyQuat<kChecked>(from.orientation(), *to.mutable_orientation());
    to.clear_orientation();
    return true;
}

template <bool kChecked> bool copyFields(const v1::ObjectFrame& from, v1::ObjectFrame& to) {
    if (!known<kChecked>(from, to))
        return false;
    to.set_id(from.id());
    if (from.has_world_from_object()) {
        if (!copyPose<kChecked>(from.world_from_object(), *to.mutable_world_from_object()))
            return false;
    } else {
        to.clear_world_from_object();
    }
    if (from.has_linear_increment()) {
        if (!copyVec3<kChecked>(from.linear_increment(), *to.mutable_linear_increment()))
            return false;
    } else {
        to.clear_linear_increment();
    }
    if (from.has_angular_increment()) {
        if (!copyVec3<kChecked>(from.angular_increment(), *to.mutable_angular_increment()))
            return false;
    } else {
        to.clear_angular_increment();
    }
    to.set_grasp(from.grasp());
    to.set_hand(from.hand());
    return true;
}

} // namespace

bool objectCopyKnowsTheSchema() {
    static const bool known = schemaKnown();
    return known;
}

void copyObject(const v1::ObjectFrame& from, v1::ObjectFrame& to) {
    if (&from == &to)
        return;
    // A copy given up half way is taken again whole: CopyFrom clears what it had set.
    if (!objectCopyKnowsTheSchema() || !copyFields<true>(from, to))
        to.CopyFrom(from);
}

void copyKnownObject(const v1::ObjectFrame& from, v1::ObjectFrame& to) {
    if (&from == &to)
        return;
    if (!objectCopyKnowsTheSchema() || !copyFields<false>(from, to))
        to.CopyFrom(from);
}

bool hasUnknownFields(const v1::ObjectFrame& o) {
    if (!plain(o))
        return true;
    if (o.has_world_from_object()) {
        const v1::Pose& p = o.world_from_object();
        if (!plain(p) || (p.has_position() && !plain(p.position())) ||
            (p.has_orientation() && !plain(p.orientation())))
            return true;
    }
    return (o.has_linear_increment() && !plain(o.linear_increment())) ||
           (o.has_angular_increment() && !plain(o.angular_increment()));
}

} // namespace handd::client
