// The test subscriber: readers of the generated types, samples copied out of their loans.
#include "tests/dds/dds_reader.hpp"

#include <chrono>
#include <stdexcept>

#include "clients/dds/bridge/publisher.hpp"
#include "handd_msgs/msg/ContactStates.h"
#include "handd_msgs/msg/Scene.h"
#include "handd_msgs/msg/Status.h"
#include "sensor_msgs/msg/JointState.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace handd::testing {

namespace {

PoseCopy copyPose(const geometry_msgs_msg_dds__Pose_& p) {
    return {p.position_.x_,    p.position_.y_,    p.position_.z_,   p.orientation_.x_,
            p.orientation_.y_, p.orientation_.z_, p.orientation_.w_};
}

// Every valid sample `reader` holds, through `copy`.
template <typename T, typename F> void takeAll(dds_entity_t reader, F&& copy) {
    constexpr int kBatch = 64;
    for (;;) {
        void* samples[kBatch] = {};
        dds_sample_info_t infos[kBatch];
        const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
        if (n <= 0)
            return;
        for (int i = 0; i < n; ++i) {
            if (infos[i].valid_data)
                copy(*static_cast<const T*>(samples[i]));
        }
        dds_return_loan(reader, samples, n);
        if (n < kBatch)
            return;
    }
}

JointStateCopy copyJoints(const sensor_msgs_msg_dds__JointState_& m) {
    JointStateCopy out;
    out.stamp_ns = stampNs(m.header_.stamp_.sec_, m.header_.stamp_.nanosec_);
    out.frame_id = m.header_.frame_id_;
    for (std::uint32_t i = 0; i < m.name_._length; ++i)
        out.names.emplace_back(m.name_._buffer[i]);
    out.position.assign(m.position_._buffer, m.position_._buffer + m.position_._length);
    return out;
}

} // namespace

Subscriber::Subscriber(std::uint32_t domain, const std::string& ns) {
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    if (participant_ < 0)
        throw std::runtime_error("test participant: " + std::string(dds_strretcode(participant_)));
    for (const dds::TopicSpec& spec : dds::topicTable()) {
        dds::QosSpec qos = spec.qos;
        qos.depth = 10000; // every sample the test has not taken yet
        dds_qos_t* q = dds::makeQos(qos);
        const std::string name = dds::ddsTopicName(ns, spec.ros_name);
        const dds_entity_t topic =
            dds_create_topic(participant_, dds::topicDescriptor(spec.id), name.c_str(), q, nullptr);
        readers_[static_cast<std::size_t>(spec.id)] =
            dds_create_reader(participant_, topic, q, nullptr);
        dds_delete_qos(q);
        if (readers_[static_cast<std::size_t>(spec.id)] < 0)
            throw std::runtime_error("reader of " + name);
    }
}

Subscriber::~Subscriber() {
    dds_delete(participant_);
}

void Subscriber::take() {
    using dds::TopicId;
    const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::steady_clock::now().time_since_epoch())
                                    .count();
    takeAll<sensor_msgs_msg_dds__JointState_>(reader(TopicId::JointStates), [&](const auto& m) {
        joint_states.push_back(copyJoints(m));
    });
    takeAll<sensor_msgs_msg_dds__JointState_>(
        reader(TopicId::JointStatesMeasured),
        [&](const auto& m) { joint_states_measured.push_back(copyJoints(m)); });
    takeAll<tf2_msgs_msg_dds__TFMessage_>(reader(TopicId::Tf), [&](const auto& m) {
        TfCopy& out = tf.emplace_back();
        for (std::uint32_t i = 0; i < m.transforms_._length; ++i) {
            const auto& t = m.transforms_._buffer[i];
            const auto& q = t.transform_.rotation_;
            const auto& p = t.transform_.translation_;
            out.push_back({stampNs(t.header_.stamp_.sec_, t.header_.stamp_.nanosec_),
                           t.header_.frame_id_, t.child_frame_id_,
                           PoseCopy{p.x_, p.y_, p.z_, q.x_, q.y_, q.z_, q.w_}});
        }
    });
    takeAll<visualization_msgs_msg_dds__MarkerArray_>(reader(TopicId::Markers), [&](const auto& m) {
        MarkerArrayCopy& out = markers.emplace_back();
        for (std::uint32_t i = 0; i < m.markers_._length; ++i) {
            const auto& k = m.markers_._buffer[i];
            out.push_back({stampNs(k.header_.stamp_.sec_, k.header_.stamp_.nanosec_),
                           k.header_.frame_id_, k.ns_, k.id_, k.type_, k.action_, copyPose(k.pose_),
                           k.scale_.x_, k.scale_.y_, k.scale_.z_, k.color_.r_, k.color_.g_,
                           k.color_.b_, k.color_.a_, k.points_._length});
        }
    });
    takeAll<handd_msgs_msg_dds__ContactStates_>(reader(TopicId::Contacts), [&](const auto& m) {
        ContactCopy& out = contacts.emplace_back();
        out.stamp_ns = stampNs(m.header_.stamp_.sec_, m.header_.stamp_.nanosec_);
        out.tick = m.tick_;
        out.seq = m.seq_;
        for (std::uint32_t h = 0; h < m.hands_._length; ++h) {
            const auto& hand = m.hands_._buffer[h];
            out.sides.emplace_back(hand.side_);
            auto& sensors = out.hands.emplace_back();
            for (std::uint32_t i = 0; i < hand.sensors_._length; ++i) {
                const auto& s = hand.sensors_._buffer[i];
                sensors.push_back(
                    {s.index_, s.object_id_, s.state_, s.transition_, s.mu_, s.mu_max_, s.fc_});
            }
        }
        for (std::uint32_t i = 0; i < m.objects_._length; ++i) {
            const auto& o = m.objects_._buffer[i];
            out.objects.push_back({o.id_, o.grasp_, o.hand_});
        }
    });
    takeAll<handd_msgs_msg_dds__Status_>(reader(TopicId::Status), [&](const auto& m) {
        StatusCopy& out = status.emplace_back();
        out = {m.daemon_connected_, m.reconnects_,      m.last_tick_, m.frames_dropped_,
               m.tick_rate_hz_,     m.devices_._length, {},           now_ns};
        for (std::uint32_t i = 0; i < m.devices_._length; ++i) {
            const auto& d = m.devices_._buffer[i];
            out.device.push_back({d.role_, d.samples_, d.errors_, d.sample_rate_hz_});
        }
    });
    takeAll<handd_msgs_msg_dds__Scene_>(
        reader(TopicId::Scene), [&](const auto& m) { scenes.push_back(m.objects_._length); });
}

} // namespace handd::testing
