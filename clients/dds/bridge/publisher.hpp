// The DDS side: one participant on the configured domain, one topic and writer per topic.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include <dds/dds.h>

#include "clients/dds/bridge/config.hpp"

namespace handd::dds {

// QoS as the config gives it, with XCDR1 (what rmw_cyclonedds reads and writes).
dds_qos_t* makeQos(const QosSpec& spec);
// The generated type of each topic.
const dds_topic_descriptor_t* topicDescriptor(TopicId id);

class Publisher {
public:
    // Throws std::runtime_error with Cyclone's reason (a bad CYCLONEDDS_URI, a domain id
    // the ports do not fit).
    explicit Publisher(const BridgeConfig& config);
    ~Publisher();
    Publisher(const Publisher&) = delete;
    Publisher& operator=(const Publisher&) = delete;

    bool enabled(TopicId id) const { return writers_[index(id)] > 0; }
    // One sample; false (logged, counted) when Cyclone refuses it.
    bool write(TopicId id, const void* sample);
    std::uint64_t writeErrors() const { return write_errors_; }
    const std::string& topicName(TopicId id) const { return names_[index(id)]; }

private:
    static std::size_t index(TopicId id) { return static_cast<std::size_t>(id); }

    dds_entity_t participant_ = 0;
    std::array<dds_entity_t, kTopicCount> topics_{};
    std::array<dds_entity_t, kTopicCount> writers_{};
    std::array<std::string, kTopicCount> names_;
    std::atomic<std::uint64_t> write_errors_{0}; // status is written by the heartbeat thread too
};

} // namespace handd::dds
