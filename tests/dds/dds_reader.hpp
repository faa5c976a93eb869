// A Cyclone DDS subscriber of handd-dds's topics, built from the same IDL, and plain copies of
// what it receives (the loans go back at once).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "clients/dds/bridge/topics.hpp"

namespace handd::testing {

struct PoseCopy {
    double px = 0, py = 0, pz = 0, qx = 0, qy = 0, qz = 0, qw = 0;
};

struct JointStateCopy {
    std::int64_t stamp_ns = 0;
    std::string frame_id;
    std::vector<std::string> names;
    std::vector<double> position;
};

struct TransformCopy {
    std::int64_t stamp_ns = 0;
    std::string parent, child;
    PoseCopy pose;
};
using TfCopy = std::vector<TransformCopy>;

struct MarkerCopy {
    std::int64_t stamp_ns = 0;
    std::string frame_id, ns;
    std::int32_t id = 0, type = 0, action = 0;
    PoseCopy pose;
    double sx = 0, sy = 0, sz = 0;
    float r = 0, g = 0, b = 0, a = 0;
    std::size_t points = 0;
};
using MarkerArrayCopy = std::vector<MarkerCopy>;

struct SensorCopy {
    std::int32_t index = 0, object_id = 0;
    std::uint8_t state = 0, transition = 0;
    double mu = 0, mu_max = 0, fc = 0;
};
struct ContactCopy {
    std::int64_t stamp_ns = 0;
    std::uint64_t tick = 0, seq = 0;
    std::vector<std::string> sides;
    std::vector<std::vector<SensorCopy>> hands;
    std::vector<std::array<std::int64_t, 3>> objects; // id, grasp, hand
};

struct DeviceCopy {
    std::uint8_t role = 0;
    std::uint64_t samples = 0, errors = 0;
    double sample_rate_hz = 0;
};
struct StatusCopy {
    bool daemon_connected = false;
    std::uint64_t reconnects = 0, last_tick = 0, frames_dropped = 0;
    double tick_rate_hz = 0;
    std::size_t devices = 0;
    std::vector<DeviceCopy> device; // each of the `devices`
    std::int64_t received_ns = 0;   // the subscriber's CLOCK_MONOTONIC at take()
};

// One participant on `domain` with a reader of each topic under namespace `ns`, of the QoS
// the topic table gives (a best-effort reader for the best-effort topics).
class Subscriber {
public:
    Subscriber(std::uint32_t domain, const std::string& ns);
    ~Subscriber();
    Subscriber(const Subscriber&) = delete;
    Subscriber& operator=(const Subscriber&) = delete;

    // What arrived since the last call, appended.
    void take();

    std::vector<JointStateCopy> joint_states, joint_states_measured;
    std::vector<TfCopy> tf;
    std::vector<MarkerArrayCopy> markers;
    std::vector<ContactCopy> contacts;
    std::vector<StatusCopy> status;
    std::vector<std::size_t> scenes; // object counts

private:
    dds_entity_t reader(dds::TopicId id) const { return readers_[static_cast<std::size_t>(id)]; }

    dds_entity_t participant_ = 0;
    std::array<dds_entity_t, dds::kTopicCount> readers_{};
};

// ns since the epoch of a builtin_interfaces/Time.
inline std::int64_t stampNs(std::int32_t sec, std::uint32_t nanosec) {
    return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec;
}

} // namespace handd::testing
