// The events the loop publishes: an object's grasp state changed, a device was lost or found,
// the scene was replaced.
#include "daemon/runtime/tick_events.hpp"

#include <algorithm>

#include "daemon/log/log.hpp"
#include "messages/convert.hpp"
#include "messages/frame_builder.hpp"
#include "messages/scene_event.hpp"

namespace handd::runtime {

v1::DeviceState toProto(drivers::DeviceState state) {
    switch (state) {
    case drivers::DeviceState::Connecting:
        return v1::DEVICE_STATE_CONNECTING;
    case drivers::DeviceState::Streaming:
        return v1::DEVICE_STATE_STREAMING;
    case drivers::DeviceState::Lost:
        return v1::DEVICE_STATE_LOST;
    }
    return v1::DEVICE_STATE_UNSPECIFIED;
}

v1::HandSide toProto(drivers::Handedness side) {
    switch (side) {
    case drivers::Handedness::Left:
        return v1::HAND_SIDE_LEFT;
    case drivers::Handedness::Right:
        return v1::HAND_SIDE_RIGHT;
    case drivers::Handedness::Unknown:
        break;
    }
    return v1::HAND_SIDE_UNSPECIFIED;
}

namespace {

const char* roleName(v1::DeviceRole role) {
    return role == v1::DEVICE_ROLE_GLOVE ? "glove" : "tracker";
}

// The hand of an object's grasp state as the protocol says it: 0 for FREE_HAND (the model: -1).
int graspHand(const model::ObjectResult& o) {
    return o.grasp == model::GraspState::FreeHand ? 0 : std::clamp(o.hand, 0, model::kMaxHands - 1);
}

} // namespace

void TickEvents::resetObjects(std::size_t count) {
    grasp_.assign(count, model::GraspState::FreeHand);
    grasp_hand_.assign(count, 0);
}

void TickEvents::sceneChanged(const std::string& scene, std::uint64_t first_seq,
                              std::int64_t now_ns) {
    if (publish_encoded_)
        publish_encoded_(messages::encodeSceneChanged(scene, first_seq, now_ns));
}

// Only the objects the step changed can have a new grasp state (it is part of what changed
// means; every object on a result's first step, as after resetObjects): in a large scene
// that is a few of thousands.
void TickEvents::grasp(const model::TickResult& result, std::uint64_t seq, std::int64_t now_ns) {
    // A grasp that changed changed its object's result: the step names every such object.
    const int changed =
        std::min(result.changed_count, static_cast<int>(result.changed_objects.size()));
    for (int k = 0; k < changed; ++k) {
        const auto i =
            static_cast<std::size_t>(result.changed_objects[static_cast<std::size_t>(k)]);
        if (i >= result.objects.size() || i >= grasp_.size() || i >= grasp_hand_.size())
            continue;
        const model::GraspState now_state = result.objects[i].grasp;
        const int now_hand = graspHand(result.objects[i]);
        if (now_state == grasp_[i] && now_hand == grasp_hand_[i])
            continue;
        if (publish_) {
            v1::Event event;
            event.set_monotonic_ns(now_ns);
            auto* g = event.mutable_grasp();
            g->set_object_id(result.objects[i].id);
            g->set_from(messages::toProto(grasp_[i]));
            g->set_to(messages::toProto(now_state));
            g->set_seq(seq);
            g->set_hand(static_cast<std::uint32_t>(now_hand));
            g->set_from_hand(static_cast<std::uint32_t>(grasp_hand_[i]));
            publish_(event);
        }
        grasp_[i] = now_state;
        grasp_hand_[i] = now_hand;
    }
}

std::string TickEvents::handLabel(int hand) const {
    return hand_count_ > 1 ? "hand " + std::to_string(hand) + " " : std::string();
}

void TickEvents::presence(int hand, v1::DeviceRole role, const std::string& spec, std::uint64_t seq,
                          std::int64_t sample_ns, std::int64_t now_ns) {
    const auto k = static_cast<std::size_t>(std::clamp(hand, 0, model::kMaxHands - 1));
    bool& present = role == v1::DEVICE_ROLE_GLOVE ? glove_present_[k] : tracker_present_[k];
    const bool fresh = seq != 0 && now_ns - sample_ns < kDeviceLostNs;
    if (fresh == present)
        return;
    present = fresh;
    const char* role_name = roleName(role);
    const std::string lost_text =
        "no sample for " + std::to_string(kDeviceLostNs / 1'000'000) + " ms";
    if (fresh)
        log::runtime().info("{}{} {}: connected, samples arriving", handLabel(hand), role_name,
                            spec);
    else
        log::runtime().warn("{}{} {}: lost, {}", handLabel(hand), role_name, spec, lost_text);
    if (!publish_)
        return;
    v1::Event event;
    event.set_monotonic_ns(now_ns);
    auto* device = event.mutable_device();
    device->set_role(role);
    device->set_connected(fresh);
    device->set_spec(spec);
    device->set_message(fresh ? "samples arriving" : lost_text);
    device->set_state(fresh ? v1::DEVICE_STATE_STREAMING : v1::DEVICE_STATE_LOST);
    device->set_hand(static_cast<std::uint32_t>(hand));
    publish_(event);
}

void TickEvents::device(const DeviceNotice& notice, const std::string& spec,
                        drivers::Handedness side) {
    const drivers::DeviceEvent& e = notice.event;
    const char* role_name = roleName(notice.role);
    if (e.kind == drivers::DeviceEvent::Kind::Error) {
        log::runtime().warn("{}{} {}: {} (later errors of this kind are counted in the status, "
                            "not logged)",
                            handLabel(notice.hand), role_name, spec, e.message);
        return;
    }
    const bool streaming = e.state == drivers::DeviceState::Streaming;
    if (e.state == drivers::DeviceState::Lost)
        log::runtime().warn("{}{} {}: lost: {}", handLabel(notice.hand), role_name, spec,
                            e.message);
    else
        log::runtime().info("{}{} {}: {}{}{}", handLabel(notice.hand), role_name, spec,
                            drivers::stateName(e.state), e.message.empty() ? "" : ": ", e.message);
    if (!publish_)
        return;
    v1::Event event;
    event.set_monotonic_ns(notice.monotonic_ns);
    auto* device = event.mutable_device();
    device->set_role(notice.role);
    device->set_connected(streaming);
    device->set_spec(spec);
    device->set_message(e.message.empty() ? drivers::stateName(e.state) : e.message);
    device->set_state(toProto(e.state));
    device->set_hand(static_cast<std::uint32_t>(std::clamp(notice.hand, 0, model::kMaxHands - 1)));
    if (notice.role == v1::DEVICE_ROLE_GLOVE)
        device->set_handedness(toProto(side));
    publish_(event);
}

} // namespace handd::runtime
