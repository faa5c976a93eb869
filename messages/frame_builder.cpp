// TickResult -> v1::Frame, Model + scene -> v1::Welcome.
#include "messages/frame_builder.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include "messages/convert.hpp"
#include "messages/openxr_joints.hpp"
#include "model/bounds.hpp"

namespace handd::messages {

namespace {

// The elements of one message type that a frame of this thread dropped, whole. Dropping by
// RemoveLast() would clear an element, and protobuf's Clear() frees a message's sub-messages:
// the frame of every object after a scene change (up to 16,384) would allocate some 80,000 of
// them and the short frames after it free them again, on the loop, for each frame of its pool
// (and a sensor's second contacts each time one comes back). Kept here instead (at most a
// largest scene's worth of a type), they go back whole into the next field that grows; every
// fill function sets every field of the element it is given, as it does for one reused in
// place.
constexpr auto kMaxSpares = static_cast<std::size_t>(model::bounds::kMaxSceneObjects);

template <class T> std::vector<std::unique_ptr<T>>& spares() {
    thread_local std::vector<std::unique_ptr<T>> kept;
    return kept;
}

// Element i of a field that holds at least i: reused when it exists, else a spare or a new
// one, so a warm Frame allocates nothing.
template <class T> T* slot(google::protobuf::RepeatedPtrField<T>* field, int i) {
    if (i < field->size())
        return field->Mutable(i);
    auto& kept = spares<T>();
    if (kept.empty())
        return field->Add();
    field->AddAllocated(kept.back().release());
    kept.pop_back();
    return field->Mutable(i);
}

template <class T> void truncate(google::protobuf::RepeatedPtrField<T>* field, int n) {
    auto& kept = spares<T>();
    while (field->size() > n) {
        std::unique_ptr<T> spare(field->ReleaseLast());
        if (kept.size() < kMaxSpares)
            kept.push_back(std::move(spare));
    }
}

void fillTiming(std::int64_t sample_ns, bool stale, std::int64_t tick_ns, v1::SampleTiming& out) {
    out.set_valid(sample_ns >= 0);
    out.set_sample_monotonic_ns(sample_ns >= 0 ? sample_ns : 0);
    out.set_age_ns(sample_ns >= 0 ? tick_ns - sample_ns : 0);
    out.set_stale(stale || sample_ns < 0);
}

void fillHand(const model::JointAngles& angles, const model::HandPose& pose, v1::HandState& out) {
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

void fillSensor(int index, const model::SensorResult& s, v1::SensorFrame& out) {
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

void fillObjectHand(const model::ObjectResult& o, v1::ObjectFrame& out) {
    // 0 for FREE_HAND (the model says -1): never on the wire, so one-hand frames keep their bytes.
    out.set_hand(o.grasp != model::GraspState::FreeHand && o.hand > 0
                     ? static_cast<std::uint32_t>(o.hand)
                     : 0u);
}

void fillObject(const model::ObjectResult& o, v1::ObjectFrame& out) {
    out.set_id(o.id);
    toProto(o.world_from_object, *out.mutable_world_from_object());
    toProto(o.linear_increment, *out.mutable_linear_increment());
    toProto(o.angular_increment, *out.mutable_angular_increment());
    out.set_grasp(toProto(o.grasp));
    fillObjectHand(o, out);
}

void fillSensors(const model::HandResult& hand,
                 google::protobuf::RepeatedPtrField<v1::SensorFrame>* sensors) {
    const int n = std::clamp(hand.sensor_count, 0, model::kMaxSensors);
    for (int i = 0; i < n; ++i)
        fillSensor(i, hand.sensors[static_cast<std::size_t>(i)], *slot(sensors, i));
    truncate(sensors, n);
}

void fillJoints(const model::HandGeometry& geometry, const model::HandPose& corrected,
                google::protobuf::RepeatedPtrField<v1::JointPose>* xr) {
    std::array<XrJoint, kOpenXrJoints> joints;
    openXrJoints(geometry, corrected, joints);
    for (int i = 0; i < kOpenXrJoints; ++i) {
        auto* j = slot(xr, i);
        toProto(joints[i].world_from_joint, *j->mutable_pose());
        j->set_radius(joints[i].radius);
    }
    truncate(xr, kOpenXrJoints);
}

void fillWrist(const model::Pose& raw_world_from_tracker, bool filtered,
               const model::HandGeometry& geometry, const model::HandResult& hand,
               v1::WristPoses& wrist) {
    toProto(raw_world_from_tracker * geometry.tracker_from_wrist, *wrist.mutable_raw());
    toProto(hand.measured_pose.world_from_wrist, *wrist.mutable_filtered());
    wrist.set_filter_on(filtered);
}

// Hand h of the frame's `hands`: the same values as a one-hand frame's top level.
void fillHandFrame(const model::Model& model, const model::TickResult& result, int h,
                   const HandTiming& timing, std::int64_t tick_ns, v1::HandFrame& out) {
    const auto& geometry = model.hands[static_cast<std::size_t>(h)];
    const auto& hand = result.hands[static_cast<std::size_t>(h)];
    out.set_side(toProto(geometry.side));
    fillTiming(timing.glove_sample_ns, timing.glove_stale, tick_ns, *out.mutable_glove());
    fillTiming(timing.tracker_sample_ns, timing.tracker_stale, tick_ns, *out.mutable_tracker());
    fillHand(hand.measured_angles, hand.measured_pose, *out.mutable_measured());
    fillHand(hand.corrected_angles, hand.corrected_pose, *out.mutable_corrected());
    fillSensors(hand, out.mutable_sensors());
    fillJoints(geometry, hand.corrected_pose, out.mutable_openxr_joints());
    fillWrist(timing.raw_world_from_tracker, timing.tracker_filtered, geometry, hand,
              *out.mutable_wrist());
}

void fillHandModel(const model::HandGeometry& geometry, v1::HandModel& hand);

v1::HandPart partOf(int finger) {
    return finger < 0 ? v1::HAND_PART_PALM
                      : static_cast<v1::HandPart>(v1::HAND_PART_THUMB + finger);
}

} // namespace

void buildFrame(const model::Model& model, const model::TickResult& result,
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

    const model::HandResult& first = result.hands[0];
    fillWrist(timing.raw_world_from_tracker, timing.tracker_filtered, model.hands[0], first,
              *out.mutable_wrist());
    fillHand(first.measured_angles, first.measured_pose, *out.mutable_measured());
    fillHand(first.corrected_angles, first.corrected_pose, *out.mutable_corrected());
    fillSensors(first, out.mutable_sensors());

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

    fillJoints(model.hands[0], first.corrected_pose, out.mutable_openxr_joints());

    auto* hands = out.mutable_hands();
    const int hand_count = std::clamp(result.hand_count, 1, model::kMaxHands);
    if (hand_count < 2) {
        truncate(hands, 0);
        return;
    }
    for (int h = 0; h < hand_count; ++h) {
        HandTiming t;
        if (h == 0) {
            t.glove_sample_ns = timing.glove_sample_ns;
            t.tracker_sample_ns = timing.tracker_sample_ns;
            t.glove_stale = timing.glove_stale;
            t.tracker_stale = timing.tracker_stale;
            t.raw_world_from_tracker = timing.raw_world_from_tracker;
            t.tracker_filtered = timing.tracker_filtered;
        } else {
            t = timing.other_hands[static_cast<std::size_t>(h - 1)];
        }
        fillHandFrame(model, result, h, t, timing.tick_monotonic_ns, *slot(hands, h));
    }
    truncate(hands, hand_count);
}

v1::Welcome buildWelcome(const model::Model& model, std::span<const model::Object> objects,
                         const WelcomeInfo& info) {
    v1::Welcome w;
    w.set_protocol_major(kProtocolMajor);
    w.set_protocol_minor(kProtocolMinor);
    w.set_daemon_version(info.daemon_version);
    w.set_tick_rate_hz(info.tick_rate_hz);
    w.mutable_clock()->set_monotonic_ns(info.monotonic_ns);
    w.mutable_clock()->set_wall_ns(info.wall_ns);
    toProto(model.params, *w.mutable_params());

    fillHandModel(model.hands[0], *w.mutable_hand());
    const int hand_count = std::clamp(model.hand_count, 1, model::kMaxHands);
    if (hand_count >= 2)
        for (int h = 0; h < hand_count; ++h)
            fillHandModel(model.hands[static_cast<std::size_t>(h)], *w.add_hands());
    toProto(objects, *w.mutable_scene());
    for (const auto& d : info.devices)
        *w.add_devices() = d;
    return w;
}

namespace {

void fillHandModel(const model::HandGeometry& geometry, v1::HandModel& hand) {
    for (int f = 0; f < model::kFingers; ++f) {
        const auto& g = geometry.fingers[f];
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
    toProto(geometry.tracker_from_wrist, *hand.mutable_tracker_from_wrist());
    hand.set_side(toProto(geometry.side));
    for (int i = 0; i < geometry.sensor_count && i < model::kMaxSensors; ++i) {
        const auto& s = geometry.sensors[i];
        auto& sm = *hand.add_sensors();
        sm.set_index(i);
        sm.set_part(partOf(s.finger));
        sm.set_segment(s.segment);
        toProto(s.wrist_position, *sm.mutable_wrist_position());
        sm.set_radius(s.radius);
    }
}

} // namespace

void toProto(std::span<const model::Object> objects, v1::Scene& out) {
    out.clear_objects();
    for (const auto& o : objects)
        toProto(o, *out.add_objects());
}

} // namespace handd::messages
