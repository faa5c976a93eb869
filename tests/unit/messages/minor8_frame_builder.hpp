// The frame builder as protocol minor 8 had it (messages/frame_builder.cpp at fe1ca2a), frozen:
// a one-hand frame of today's builder must be these bytes.
#pragma once

#include <algorithm>
#include <array>

#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "messages/openxr_joints.hpp"

namespace handd::testing::minor8 {

using namespace handd::messages;
using messages::toProto;

// Reuses a repeated field's element i when it exists, so a warm Frame allocates nothing.
template <class T> inline T* slot(google::protobuf::RepeatedPtrField<T>* field, int i) {
    return i < field->size() ? field->Mutable(i) : field->Add();
}

template <class T> inline void truncate(google::protobuf::RepeatedPtrField<T>* field, int n) {
    while (field->size() > n)
        field->RemoveLast();
}

inline void fillTiming(std::int64_t sample_ns, bool stale, std::int64_t tick_ns,
                       v1::SampleTiming& out) {
    out.set_valid(sample_ns >= 0);
    out.set_sample_monotonic_ns(sample_ns >= 0 ? sample_ns : 0);
    out.set_age_ns(sample_ns >= 0 ? tick_ns - sample_ns : 0);
    out.set_stale(stale || sample_ns < 0);
}

inline void fillHand(const model::JointAngles& angles, const model::HandPose& pose,
                     v1::HandState& out) {
    auto* a = out.mutable_joint_angles();
    a->Resize(model::kJoints, 0.0);
    for (int i = 0; i < model::kJoints; ++i)
        a->Set(i, angles[i]);
    toProto(pose.world_from_wrist, *out.mutable_world_from_wrist());
    auto* bones = out.mutable_bones();
    int b = 0;
    for (int f = 0; f < model::kFingers; ++f)
        for (int k = 0; k <= model::kSegmentsPerFinger; ++k)
            toProto(pose.bone[f][k], *slot(bones, b++));
    truncate(bones, b);
}

inline void fillSensor(int index, const model::SensorResult& s, v1::SensorFrame& out) {
    out.set_index(index);
    out.set_state(toProto(s.state));
    out.set_transition(toProto(s.transition));
    out.set_object_id(s.object_id);
    toProto(s.measured_centre, *out.mutable_measured_centre());
    toProto(s.corrected_centre, *out.mutable_corrected_centre());
    toProto(s.displayed_centre, *out.mutable_displayed_centre());
    toProto(s.normal, *out.mutable_normal());
    out.set_fc(s.profile.fc);
    out.set_fn(s.profile.fn);
    out.set_ft_norm(s.profile.ft_norm);
    toProto(s.profile.ft, *out.mutable_ft());
    out.set_mu(s.profile.mu);
    out.set_residual_penetration(s.residual_penetration);
    out.set_limit_reached(s.limit_reached);
    out.set_ft_reference_norm(s.profile.ft_reference_norm);
    auto* also = out.mutable_also();
    for (int j = 0; j < s.also_count; ++j) {
        const model::ContactResult& c = s.also[static_cast<std::size_t>(j)];
        v1::SensorContact& m = *slot(also, j);
        m.set_object_id(c.object_id);
        m.set_state(toProto(c.state));
        m.set_transition(toProto(c.transition));
        toProto(c.corrected_centre, *m.mutable_corrected_centre());
        toProto(c.normal, *m.mutable_normal());
        m.set_fc(c.profile.fc);
        m.set_fn(c.profile.fn);
        m.set_ft_norm(c.profile.ft_norm);
        m.set_ft_reference_norm(c.profile.ft_reference_norm);
        m.set_mu(c.profile.mu);
    }
    truncate(also, s.also_count);
}

inline void fillObject(const model::ObjectResult& o, v1::ObjectFrame& out) {
    out.set_id(o.id);
    toProto(o.world_from_object, *out.mutable_world_from_object());
    toProto(o.linear_increment, *out.mutable_linear_increment());
    toProto(o.angular_increment, *out.mutable_angular_increment());
    out.set_grasp(toProto(o.grasp));
}

inline v1::HandPart partOf(int finger) {
    return finger < 0 ? v1::HAND_PART_PALM
                      : static_cast<v1::HandPart>(v1::HAND_PART_THUMB + finger);
}

inline void buildFrame(const model::Model& model, const model::TickResult& result,
                       const FrameTiming& timing, v1::Frame& out, FrameObjects which) {
    out.set_seq(timing.seq);
    out.set_tick(result.tick);
    out.set_time_s(result.time_s);
    out.set_tick_monotonic_ns(timing.tick_monotonic_ns);
    out.set_tick_wall_ns(timing.tick_wall_ns);
    fillTiming(timing.glove_sample_ns, timing.glove_stale, timing.tick_monotonic_ns,
               *out.mutable_glove());
    fillTiming(timing.tracker_sample_ns, timing.tracker_stale, timing.tick_monotonic_ns,
               *out.mutable_tracker());

    v1::WristPoses& wrist = *out.mutable_wrist();
    toProto(timing.raw_world_from_tracker * model.hands[0].tracker_from_wrist,
            *wrist.mutable_raw());
    toProto(result.hands[0].measured_pose.world_from_wrist, *wrist.mutable_filtered());
    wrist.set_filter_on(timing.tracker_filtered);

    fillHand(result.hands[0].measured_angles, result.hands[0].measured_pose,
             *out.mutable_measured());
    fillHand(result.hands[0].corrected_angles, result.hands[0].corrected_pose,
             *out.mutable_corrected());

    auto* sensors = out.mutable_sensors();
    const int n = std::clamp(result.hands[0].sensor_count, 0, model::kMaxSensors);
    for (int i = 0; i < n; ++i)
        fillSensor(i, result.hands[0].sensors[i], *slot(sensors, i));
    truncate(sensors, n);

    auto* objects = out.mutable_objects();
    const int m = static_cast<int>(result.objects.size());
    const int changed = std::clamp(result.changed_count, 0, m);
    if (which == FrameObjects::All || changed == m) {
        for (int i = 0; i < m; ++i)
            fillObject(result.objects[static_cast<std::size_t>(i)], *slot(objects, i));
        truncate(objects, m);
        out.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
        out.clear_objects_base_seq();
    } else {
        for (int k = 0; k < changed; ++k) {
            const auto i =
                static_cast<std::size_t>(result.changed_objects[static_cast<std::size_t>(k)]);
            fillObject(result.objects[i], *slot(objects, k));
        }
        truncate(objects, changed);
        out.set_objects_scope(v1::OBJECTS_SCOPE_CHANGED);
        out.set_objects_base_seq(timing.seq - 1);
    }

    std::array<XrJoint, kOpenXrJoints> joints;
    openXrJoints(model.hands[0], result.hands[0].corrected_pose, joints);
    auto* xr = out.mutable_openxr_joints();
    for (int i = 0; i < kOpenXrJoints; ++i) {
        auto* j = slot(xr, i);
        toProto(joints[i].world_from_joint, *j->mutable_pose());
        j->set_radius(joints[i].radius);
    }
    truncate(xr, kOpenXrJoints);
}

inline v1::Welcome buildWelcome(const model::Model& model, std::span<const model::Object> objects,
                                const WelcomeInfo& info) {
    v1::Welcome w;
    w.set_protocol_major(kProtocolMajor);
    w.set_protocol_minor(kProtocolMinor);
    w.set_daemon_version(info.daemon_version);
    w.set_tick_rate_hz(info.tick_rate_hz);
    w.mutable_clock()->set_monotonic_ns(info.monotonic_ns);
    w.mutable_clock()->set_wall_ns(info.wall_ns);
    toProto(model.params, *w.mutable_params());

    auto& hand = *w.mutable_hand();
    for (int f = 0; f < model::kFingers; ++f) {
        const auto& g = model.hands[0].fingers[f];
        auto& fm = *hand.add_fingers();
        fm.set_part(partOf(f));
        toProto(g.wrist_from_base, *fm.mutable_wrist_from_base());
        for (double len : g.segment_length)
            fm.add_segment_length(len);
        for (const auto& lim : g.limits) {
            auto& l = *fm.add_limits();
            l.set_lower(lim.lower);
            l.set_upper(lim.upper);
        }
        fm.set_lateral_opening(g.lateral_opening);
    }
    toProto(model.hands[0].tracker_from_wrist, *hand.mutable_tracker_from_wrist());
    hand.set_side(toProto(model.hands[0].side));
    for (int i = 0; i < model.hands[0].sensor_count && i < model::kMaxSensors; ++i) {
        const auto& s = model.hands[0].sensors[i];
        auto& sm = *hand.add_sensors();
        sm.set_index(i);
        sm.set_part(partOf(s.finger));
        sm.set_segment(s.segment);
        toProto(s.wrist_position, *sm.mutable_wrist_position());
        sm.set_radius(s.radius);
    }
    toProto(objects, *w.mutable_scene());
    for (const auto& d : info.devices)
        *w.add_devices() = d;
    return w;
}

} // namespace handd::testing::minor8
