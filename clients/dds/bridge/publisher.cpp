// Cyclone DDS entities and writes.
#include "clients/dds/bridge/publisher.hpp"

#include <cstdio>
#include <stdexcept>

#include <handd_msgs/msg/ContactStates.h>
#include <handd_msgs/msg/GraspEvent.h>
#include <handd_msgs/msg/Scene.h>
#include <handd_msgs/msg/Status.h>
#include <sensor_msgs/msg/JointState.h>
#include <tf2_msgs/msg/TFMessage.h>
#include <visualization_msgs/msg/MarkerArray.h>

namespace handd::dds {

namespace {

[[noreturn]] void ddsFail(const std::string& what, dds_return_t rc) {
    throw std::runtime_error("DDS: " + what + ": " + dds_strretcode(rc));
}

} // namespace

dds_qos_t* makeQos(const QosSpec& spec) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos,
                         spec.reliability == Reliability::Reliable ? DDS_RELIABILITY_RELIABLE
                                                                   : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(qos, spec.durability == Durability::TransientLocal
                                 ? DDS_DURABILITY_TRANSIENT_LOCAL
                                 : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, spec.depth);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    return qos;
}

const dds_topic_descriptor_t* topicDescriptor(TopicId id) {
    switch (id) {
    case TopicId::JointStates:
    case TopicId::JointStatesMeasured:
        return &sensor_msgs_msg_dds__JointState__desc;
    case TopicId::Tf:
        return &tf2_msgs_msg_dds__TFMessage__desc;
    case TopicId::Markers:
        return &visualization_msgs_msg_dds__MarkerArray__desc;
    case TopicId::Contacts:
        return &handd_msgs_msg_dds__ContactStates__desc;
    case TopicId::GraspEvents:
        return &handd_msgs_msg_dds__GraspEvent__desc;
    case TopicId::Status:
        return &handd_msgs_msg_dds__Status__desc;
    case TopicId::Scene:
        return &handd_msgs_msg_dds__Scene__desc;
    }
    return nullptr;
}

Publisher::Publisher(const BridgeConfig& config) {
    participant_ = dds_create_participant(config.domain_id, nullptr, nullptr);
    if (participant_ < 0)
        ddsFail("participant on domain " + std::to_string(config.domain_id), participant_);
    for (const TopicSpec& spec : topicTable()) {
        const std::size_t i = index(spec.id);
        const TopicSetting& setting = config.topics[i];
        if (!setting.enabled)
            continue;
        names_[i] = ddsTopicName(config.ns, setting.ros_name);
        dds_qos_t* qos = makeQos(setting.qos);
        topics_[i] = dds_create_topic(participant_, topicDescriptor(spec.id), names_[i].c_str(),
                                      qos, nullptr);
        if (topics_[i] < 0) {
            dds_delete_qos(qos);
            dds_delete(participant_);
            ddsFail("topic " + names_[i], topics_[i]);
        }
        writers_[i] = dds_create_writer(participant_, topics_[i], qos, nullptr);
        dds_delete_qos(qos);
        if (writers_[i] < 0) {
            dds_delete(participant_);
            ddsFail("writer of " + names_[i], writers_[i]);
        }
    }
}

Publisher::~Publisher() {
    dds_delete(participant_);
}

bool Publisher::write(TopicId id, const void* sample) {
    const dds_entity_t writer = writers_[index(id)];
    if (writer <= 0)
        return false;
    const dds_return_t rc = dds_write(writer, sample);
    if (rc == DDS_RETCODE_OK)
        return true;
    // Rare (a reliable reader that stopped acknowledging beyond the blocking time); one line
    // per thousand keeps a stuck peer from flooding the journal.
    const std::uint64_t errors = ++write_errors_;
    if (errors % 1000 == 1)
        std::fprintf(stderr, "handd-dds: write on %s failed: %s (%llu so far)\n",
                     names_[index(id)].c_str(), dds_strretcode(rc),
                     static_cast<unsigned long long>(errors));
    return false;
}

} // namespace handd::dds
