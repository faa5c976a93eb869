// handd's own message types of a frame and of the daemon: contacts, status, scene, grasps.
#include <algorithm>

#include "clients/dds/bridge/messages.hpp"
#include "handd/hands.hpp"

namespace handd::dds {

namespace {

template <typename Seq, typename T> Seq sequence(std::vector<T>& items) {
    return {static_cast<std::uint32_t>(items.size()), static_cast<std::uint32_t>(items.size()),
            items.data(), false};
}

builtin_interfaces_msg_dds__Time_ sampleTime(const v1::Frame& frame,
                                             const v1::SampleTiming& timing) {
    return timing.valid() ? rosTime(frame.tick_wall_ns() - timing.age_ns())
                          : builtin_interfaces_msg_dds__Time_{0, 0};
}

std::uint8_t small(int value) {
    return static_cast<std::uint8_t>(value < 0 || value > 255 ? 0 : value);
}

} // namespace

bool ContactBuilder::fill(const v1::Frame& frame, const DaemonView& daemon, const Names& names,
                          const std::vector<handd_msgs_msg_dds__ObjectGrasp_>& objects) {
    hands_.clear();
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        const client::FrameHand hand = client::frameHand(frame, h, daemon.welcomeMessage());
        std::vector<handd_msgs_msg_dds__SensorContact_>& sensors = sensors_[h];
        sensors.clear();
        const int count = std::min(hand.sensors().size(), kMaxSensors);
        for (int i = 0; i < count; ++i) {
            const v1::SensorFrame& s = hand.sensors().Get(i);
            handd_msgs_msg_dds__SensorContact_& c = sensors.emplace_back();
            c.index_ = s.index();
            c.state_ = small(s.state());
            c.transition_ = small(s.transition());
            c.object_id_ = s.object_id();
            c.mu_ = s.mu();
            c.mu_max_ = s.object_id() >= 0 ? daemon.muMax(s.object_id()) : 0.0;
            c.fc_ = s.fc();
            c.fn_ = s.fn();
            c.ft_norm_ = s.ft_norm();
            c.corrected_centre_ = {s.corrected_centre().x(), s.corrected_centre().y(),
                                   s.corrected_centre().z()};
            c.normal_ = {s.normal().x(), s.normal().y(), s.normal().z()};
            c.limit_reached_ = s.limit_reached();
        }
        handd_msgs_msg_dds__HandContacts_& out = hands_.emplace_back();
        out.side_ = const_cast<char*>(sideName(sideIndex(hand.side())));
        out.hand_ = static_cast<std::uint32_t>(h);
        out.glove_sample_ = sampleTime(frame, hand.glove());
        out.tracker_sample_ = sampleTime(frame, hand.tracker());
        out.glove_stale_ = hand.glove().stale();
        out.tracker_stale_ = hand.tracker().stale();
        out.sensors_ = sequence<dds_sequence_handd_msgs_msg_dds__SensorContact_>(sensors);
    }
    msg_.header_ = {rosTime(frame.tick_wall_ns()), cText(names.world())};
    msg_.tick_ = frame.tick();
    msg_.seq_ = frame.seq();
    msg_.hands_ = sequence<dds_sequence_handd_msgs_msg_dds__HandContacts_>(hands_);
    // The sample only reads them (Cyclone's C types hold non-const pointers).
    auto& grasps = const_cast<std::vector<handd_msgs_msg_dds__ObjectGrasp_>&>(objects);
    msg_.objects_ = sequence<dds_sequence_handd_msgs_msg_dds__ObjectGrasp_>(grasps);
    return true;
}

void StatusBuilder::fill(const DaemonView& daemon, const Names& names, std::int64_t now_wall_ns,
                         std::uint64_t reconnects, std::uint64_t frames_dropped, bool silent) {
    devices_.clear();
    if (daemon.connected()) {
        for (const v1::DeviceStatus& d : daemon.devices()) {
            handd_msgs_msg_dds__DeviceHealth_& out = devices_.emplace_back();
            out.role_ = small(d.role());
            out.spec_ = cText(d.spec());
            out.hand_ = d.hand();
            out.connected_ = d.connected();
            out.state_ = small(d.state());
            out.sample_rate_hz_ = d.sample_rate_hz();
            out.last_sample_age_ns_ = d.last_sample_age_ns();
            out.samples_ = d.samples();
            out.errors_ = d.errors();
            out.resyncs_ = d.resyncs();
            out.reconnects_ = d.reconnects();
            out.last_error_ = cText(d.last_error());
        }
    }
    const v1::Welcome& welcome = daemon.welcomeMessage();
    msg_.header_ = {rosTime(now_wall_ns), cText(names.world())};
    // A session whose daemon says nothing (hung, stopped) is not one a watchdog should trust.
    msg_.daemon_connected_ = daemon.connected() && !silent;
    msg_.endpoint_ = cText(daemon.endpoint());
    msg_.daemon_version_ = cText(welcome.daemon_version());
    msg_.tick_rate_hz_ = welcome.tick_rate_hz();
    msg_.last_tick_ = daemon.lastTick();
    msg_.hands_ = daemon.connected() ? static_cast<std::uint32_t>(client::handCount(welcome)) : 0;
    msg_.reconnects_ = reconnects;
    msg_.frames_dropped_ = frames_dropped;
    msg_.devices_ = sequence<dds_sequence_handd_msgs_msg_dds__DeviceHealth_>(devices_);
}

void SceneBuilder::fill(const DaemonView& daemon, const Names& names, std::int64_t now_wall_ns) {
    objects_.clear();
    for (const v1::Object& o : daemon.objects()) {
        handd_msgs_msg_dds__SceneObject_& out = objects_.emplace_back();
        out.id_ = o.id();
        out.shape_ = small(o.shape().kind());
        out.radius_ = o.shape().radius();
        out.half_height_ = o.shape().half_height();
        out.half_extents_ = {o.shape().half_extents().x(), o.shape().half_extents().y(),
                             o.shape().half_extents().z()};
        out.mu_max_ = daemon.muMax(o.id());
        const v1::Pose& p = o.world_from_object();
        out.initial_pose_ = {
            {p.position().x(), p.position().y(), p.position().z()},
            {p.orientation().x(), p.orientation().y(), p.orientation().z(), p.orientation().w()}};
    }
    msg_.header_ = {rosTime(now_wall_ns), cText(names.world())};
    msg_.first_seq_ = daemon.sceneFirstSeq();
    msg_.objects_ = sequence<dds_sequence_handd_msgs_msg_dds__SceneObject_>(objects_);
}

handd_msgs_msg_dds__GraspEvent_ graspEventSample(const v1::Event& event, const DaemonView& daemon,
                                                 const Names& names) {
    const v1::GraspEvent& g = event.grasp();
    handd_msgs_msg_dds__GraspEvent_ out{};
    out.header_ = {rosTime(daemon.wallFromMonotonic(event.monotonic_ns())),
                   const_cast<char*>(names.world().c_str())};
    out.object_id_ = g.object_id();
    out.from_state_ = small(g.from());
    out.to_state_ = small(g.to());
    out.hand_ = g.hand();
    out.from_hand_ = g.from_hand();
    out.seq_ = g.seq();
    return out;
}

} // namespace handd::dds
