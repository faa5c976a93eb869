// The events a tick can cause: an object's grasp state changed, a device was lost or found.
#include "daemon/runtime/tick_events.hpp"

#include "daemon/log/log.hpp"
#include "daemon/protocol/convert.hpp"

namespace handd::runtime {

void TickEvents::resetObjects(std::size_t count) {
    grasp_.assign(count, model::GraspState::FreeHand);
}

void TickEvents::grasp(const model::TickResult& result, std::uint64_t seq, std::int64_t now_ns) {
    for (std::size_t i = 0; i < result.objects.size() && i < grasp_.size(); ++i) {
        const model::GraspState now_state = result.objects[i].grasp;
        if (now_state == grasp_[i])
            continue;
        if (publish_) {
            v1::Event event;
            event.set_monotonic_ns(now_ns);
            auto* g = event.mutable_grasp();
            g->set_object_id(result.objects[i].id);
            g->set_from(protocol::toProto(grasp_[i]));
            g->set_to(protocol::toProto(now_state));
            g->set_seq(seq);
            publish_(event);
        }
        grasp_[i] = now_state;
    }
}

void TickEvents::presence(v1::DeviceRole role, const std::string& spec, std::uint64_t seq,
                          std::int64_t sample_ns, std::int64_t now_ns) {
    bool& present = role == v1::DEVICE_ROLE_GLOVE ? glove_present_ : tracker_present_;
    const bool fresh = seq != 0 && now_ns - sample_ns < kDeviceLostNs;
    if (fresh == present)
        return;
    present = fresh;
    const char* role_name = role == v1::DEVICE_ROLE_GLOVE ? "glove" : "tracker";
    const std::string lost_text =
        "no sample for " + std::to_string(kDeviceLostNs / 1'000'000) + " ms";
    if (fresh)
        log::runtime().info("{} {}: connected, samples arriving", role_name, spec);
    else
        log::runtime().warn("{} {}: lost, {}", role_name, spec, lost_text);
    if (!publish_)
        return;
    v1::Event event;
    event.set_monotonic_ns(now_ns);
    auto* device = event.mutable_device();
    device->set_role(role);
    device->set_connected(fresh);
    device->set_spec(spec);
    device->set_message(fresh ? "samples arriving" : lost_text);
    publish_(event);
}

} // namespace handd::runtime
