// The daemon's state kept from its Welcome, events and frames.
#include "clients/dds/bridge/daemon_view.hpp"

#include "handd/hands.hpp"

namespace handd::dds {

namespace {
// Sensor indices come from the wire: a model naming one beyond this is not sized by it.
constexpr std::int32_t kMaxSensorIndex = 1024;
} // namespace

void DaemonView::welcome(const v1::Welcome& welcome, const std::string& endpoint) {
    welcome_ = welcome;
    endpoint_ = endpoint;
    connected_ = true;
    scene(welcome.scene(), 0);
    sensor_radius_.clear();
    const int hands = client::handCount(welcome);
    for (int h = 0; h < hands; ++h) {
        std::vector<double>& radius = sensor_radius_.emplace_back();
        for (const v1::SensorModel& sensor : client::handModel(welcome, h).sensors()) {
            if (sensor.index() < 0 || sensor.index() >= kMaxSensorIndex)
                continue;
            if (radius.size() <= static_cast<std::size_t>(sensor.index()))
                radius.resize(static_cast<std::size_t>(sensor.index()) + 1, 0.0);
            radius[static_cast<std::size_t>(sensor.index())] = sensor.radius();
        }
    }
    devices_.assign(welcome.devices().begin(), welcome.devices().end());
    wall_minus_monotonic_ns_ = welcome.clock().wall_ns() - welcome.clock().monotonic_ns();
}

void DaemonView::scene(const v1::Scene& scene, std::uint64_t first_seq) {
    objects_.assign(scene.objects().begin(), scene.objects().end());
    object_index_.clear();
    for (std::size_t i = 0; i < objects_.size(); ++i)
        object_index_[objects_[i].id()] = i;
    scene_first_seq_ = first_seq;
}

void DaemonView::device(const v1::DeviceEvent& event) {
    for (v1::DeviceStatus& device : devices_) {
        if (device.role() == event.role() && device.spec() == event.spec() &&
            device.hand() == event.hand()) {
            device.set_connected(event.connected());
            if (event.state() != v1::DEVICE_STATE_UNSPECIFIED)
                device.set_state(event.state());
            if (!event.connected())
                device.set_last_error(event.message());
            return;
        }
    }
}

void DaemonView::status(const v1::Status& status) {
    // The daemon's own counters and rates, as of its reply; the sample ages the frames give
    // after it are fresher, so they stay.
    for (const v1::DeviceStatus& fresh : status.devices()) {
        for (v1::DeviceStatus& device : devices_) {
            if (device.role() != fresh.role() || device.spec() != fresh.spec() ||
                device.hand() != fresh.hand())
                continue;
            const std::int64_t age = device.last_sample_age_ns();
            device = fresh;
            device.set_last_sample_age_ns(age);
            break;
        }
    }
}

void DaemonView::frame(const v1::Frame& frame) {
    last_tick_ = frame.tick();
    wall_minus_monotonic_ns_ = frame.tick_wall_ns() - frame.tick_monotonic_ns();
    const int hands = client::handCount(frame);
    for (int h = 0; h < hands; ++h) {
        const client::FrameHand hand = client::frameHand(frame, h, welcome_);
        for (v1::DeviceStatus& device : devices_) {
            if (static_cast<int>(device.hand()) != h)
                continue;
            const v1::SampleTiming& timing =
                device.role() == v1::DEVICE_ROLE_GLOVE ? hand.glove() : hand.tracker();
            if (timing.valid())
                device.set_last_sample_age_ns(timing.age_ns());
        }
    }
}

const v1::Object* DaemonView::object(std::int32_t id) const {
    const auto it = object_index_.find(id);
    return it == object_index_.end() ? nullptr : &objects_[it->second];
}

double DaemonView::muMax(std::int32_t id) const {
    // The daemon sends every object's effective µmax (a scene file's object without one has the
    // default filled in), and proto3 cannot tell 0 from absent: a 0 is a frictionless object's
    // own, never "unset". The default is for an id the scene does not have.
    const v1::Object* o = object(id);
    return o != nullptr ? o->mu_max() : welcome_.params().mu_max();
}

double DaemonView::sensorRadius(int hand, std::int32_t index) const {
    if (hand < 0 || static_cast<std::size_t>(hand) >= sensor_radius_.size() || index < 0)
        return 0.0;
    const std::vector<double>& radius = sensor_radius_[static_cast<std::size_t>(hand)];
    return static_cast<std::size_t>(index) < radius.size() ? radius[static_cast<std::size_t>(index)]
                                                           : 0.0;
}

} // namespace handd::dds
