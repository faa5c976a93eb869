// What handd-dds knows of the daemon between frames: its Welcome, scene, devices and clock.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::dds {

class DaemonView {
public:
    // A new session: everything from its Welcome.
    void welcome(const v1::Welcome& welcome, const std::string& endpoint);
    // The scene was replaced (SceneChanged).
    void scene(const v1::Scene& scene, std::uint64_t first_seq);
    // A device changed state (DeviceEvent).
    void device(const v1::DeviceEvent& event);
    // A status reply (StatusRequest): the devices' counters, rates, states and last errors.
    void status(const v1::Status& status);
    // A frame: the clocks' offset and the samples' ages.
    void frame(const v1::Frame& frame);
    void disconnected() { connected_ = false; }

    bool connected() const { return connected_; }
    const v1::Welcome& welcomeMessage() const { return welcome_; }
    const std::string& endpoint() const { return endpoint_; }
    const std::vector<v1::Object>& objects() const { return objects_; }
    std::uint64_t sceneFirstSeq() const { return scene_first_seq_; }
    const v1::Object* object(std::int32_t id) const;
    // The object's µmax as the daemon sent it (0: frictionless); the daemon's default
    // (Params.mu_max) for an id the scene lacks.
    double muMax(std::int32_t id) const;
    // Sensor `index`'s radius on hand `hand` (0 when the model does not list it).
    double sensorRadius(int hand, std::int32_t index) const;
    const std::vector<v1::DeviceStatus>& devices() const { return devices_; }
    std::uint64_t lastTick() const { return last_tick_; }
    // CLOCK_MONOTONIC of the daemon's host in CLOCK_REALTIME ns, from the last frame (the
    // Welcome's clock sample before the first).
    std::int64_t wallFromMonotonic(std::int64_t monotonic_ns) const {
        return monotonic_ns + wall_minus_monotonic_ns_;
    }

private:
    v1::Welcome welcome_;
    std::string endpoint_;
    bool connected_ = false;
    std::vector<v1::Object> objects_;
    std::unordered_map<std::int32_t, std::size_t> object_index_;
    std::uint64_t scene_first_seq_ = 0;
    std::vector<std::vector<double>> sensor_radius_; // [hand][index]
    std::vector<v1::DeviceStatus> devices_;
    std::uint64_t last_tick_ = 0;
    std::int64_t wall_minus_monotonic_ns_ = 0;
};

} // namespace handd::dds
