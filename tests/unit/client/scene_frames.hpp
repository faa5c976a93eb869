// Hand-built frames of object deltas for the kept-scene tests: objects, COMPLETE and CHANGED.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "handd/v1/handd.pb.h"

namespace handd::testing {

// An object whose every field says `id` and `version`, so any mix-up shows.
inline v1::ObjectFrame objectAt(std::int32_t id, double version) {
    v1::ObjectFrame o;
    o.set_id(id);
    auto* p = o.mutable_world_from_object();
    p->mutable_position()->set_x(id + version);
    p->mutable_position()->set_y(-version);
    p->mutable_position()->set_z(0.001 * id);
    p->mutable_orientation()->set_w(1.0);
    p->mutable_orientation()->set_z(version * 1e-3);
    o.mutable_linear_increment()->set_x(version * 1e-6);
    o.mutable_angular_increment()->set_y(id * 1e-7);
    o.set_grasp(static_cast<int>(version) % 2 ? v1::GRASP_STATE_GRASPING
                                              : v1::GRASP_STATE_FREE_HAND);
    return o;
}

inline v1::Frame completeFrame(std::uint64_t seq, const std::vector<v1::ObjectFrame>& objects,
                               v1::ObjectsScope scope = v1::OBJECTS_SCOPE_COMPLETE) {
    v1::Frame f;
    f.set_seq(seq);
    f.set_tick(seq);
    f.set_objects_scope(scope);
    for (const auto& o : objects)
        *f.add_objects() = o;
    return f;
}

inline v1::Frame changedFrame(std::uint64_t seq, std::uint64_t base,
                              const std::vector<v1::ObjectFrame>& objects) {
    v1::Frame f = completeFrame(seq, objects, v1::OBJECTS_SCOPE_CHANGED);
    f.set_objects_base_seq(base);
    return f;
}

// Bit for bit: the same bytes (deterministic serialisation of the same values).
inline std::string bytesOf(const google::protobuf::Message& m) {
    std::string out;
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    m.SerializeToCodedStream(&coded);
    return out;
}

} // namespace handd::testing
