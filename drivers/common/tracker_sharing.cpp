// Tracker specs grouped by the device they name; a shared driver's samples routed by sensor.
#include "drivers/common/tracker_sharing.hpp"

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <system_error>

namespace handd::drivers {
namespace {

// One driver and the handles that share it. The device thread delivers under route_mutex_,
// so that a handle's stop() returns only once its sink is no longer being called (the
// caller may destroy what the sink writes to), while the other handles go on.
class SharedDevice {
public:
    SharedDevice(std::unique_ptr<TrackerDriver> driver, const std::vector<int>& sensors)
        : driver_(std::move(driver)) {
        for (int s : sensors)
            routes_.push_back(Route{s, {}, 0});
        listeners_.resize(sensors.size());
        driver_->setListener([this](const DeviceEvent& e) {
            std::lock_guard lock(listener_mutex_);
            for (const DeviceListener& l : listeners_)
                if (l)
                    l(e);
        });
    }
    ~SharedDevice() { driver_->stop(); }

    void start(std::size_t route, TrackerSink sink) {
        std::lock_guard control(control_mutex_);
        bool was_running = false;
        {
            std::lock_guard lock(route_mutex_);
            was_running = bool(routes_[route].sink);
            routes_[route].sink = std::move(sink);
        }
        if (was_running || running_++ > 0)
            return;
        driver_->start([this](const TrackerSample& s) { deliver(s); });
    }

    void stop(std::size_t route) {
        std::lock_guard control(control_mutex_);
        {
            std::lock_guard lock(route_mutex_);
            if (!routes_[route].sink)
                return;
            routes_[route].sink = nullptr;
        }
        if (--running_ == 0)
            driver_->stop();
    }

    void setListener(std::size_t route, DeviceListener listener) {
        std::lock_guard lock(listener_mutex_);
        listeners_[route] = std::move(listener);
    }

    const DeviceHealth& health() const { return driver_->health(); }

private:
    struct Route {
        int sensor = 0;
        TrackerSink sink;
        std::uint64_t seq = 0; // each handle's samples are numbered as a device's are
    };

    void deliver(const TrackerSample& sample) {
        std::lock_guard lock(route_mutex_);
        for (Route& r : routes_) {
            if (r.sensor != sample.sensor || !r.sink)
                continue;
            TrackerSample mine = sample;
            mine.seq = ++r.seq;
            r.sink(mine);
        }
    }

    std::unique_ptr<TrackerDriver> driver_;
    std::mutex control_mutex_; // start and stop, one at a time
    int running_ = 0;          // handles started and not stopped
    std::mutex route_mutex_;
    std::vector<Route> routes_;
    std::mutex listener_mutex_;
    std::vector<DeviceListener> listeners_;
};

class SharedHandle final : public TrackerDriver {
public:
    SharedHandle(std::shared_ptr<SharedDevice> device, std::size_t route, std::string spec)
        : device_(std::move(device))
        , route_(route)
        , spec_(std::move(spec)) {}
    ~SharedHandle() override { stop(); }

    std::string spec() const override { return spec_; }
    void start(TrackerSink sink) override { device_->start(route_, std::move(sink)); }
    void stop() override { device_->stop(route_); }
    const DeviceHealth& health() const override { return device_->health(); }
    void setListener(DeviceListener listener) override {
        device_->setListener(route_, std::move(listener));
    }

private:
    std::shared_ptr<SharedDevice> device_;
    std::size_t route_;
    std::string spec_;
};

std::string quoted(const std::string& s) {
    return "\"" + s + "\"";
}

// The first key whose value differs, or "" when the settings agree.
std::string differingKey(const SensorClaim& a, const SensorClaim& b) {
    for (const auto& [key, value] : a.options) {
        const auto it = b.options.find(key);
        if (it == b.options.end() || it->second != value)
            return key;
    }
    for (const auto& [key, value] : b.options)
        if (!a.options.contains(key))
            return key;
    return {};
}

// Requests' indices grouped by device, groups in the order of their first request.
std::vector<std::vector<std::size_t>> groupByDevice(const std::vector<SensorRequest>& requests) {
    std::vector<std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < requests.size(); ++i) {
        const auto same = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
            return requests[g.front()].claim.device == requests[i].claim.device;
        });
        if (same == groups.end()) {
            groups.push_back({i});
            continue;
        }
        const SensorClaim& now = requests[i].claim;
        for (std::size_t j : *same) {
            const SensorClaim& before = requests[j].claim;
            const std::string key = differingKey(before, now);
            const std::string both = "tracker specs " + quoted(before.spec) + " and " +
                                     quoted(now.spec) + " name one device (" + now.device + ")";
            if (!key.empty()) {
                const auto value = [&](const SensorClaim& c) {
                    const auto it = c.options.find(key);
                    return it == c.options.end() ? std::string("none") : it->second;
                };
                throw SharingError(j, i,
                                   both + " with different " + quoted(key) + " (" + value(before) +
                                       " and " + value(now) +
                                       "): give the device the same settings in every spec");
            }
            if (before.sensor == now.sensor)
                throw SharingError(j, i,
                                   both + " and the same " + now.selector + " " +
                                       std::to_string(now.sensor) +
                                       ": each spec must take a sensor of its own");
        }
        same->push_back(i);
    }
    return groups;
}

} // namespace

SensorClaim claimOf(const ParsedSpec& parsed, std::string device, std::string_view selector,
                    std::initializer_list<std::string_view> address_keys) {
    SensorClaim claim;
    claim.spec = parsed.text;
    claim.device = std::move(device);
    claim.selector = std::string(selector);
    claim.sensor = static_cast<int>(parsed.integer(selector));
    for (const auto& [key, value] : parsed.values) {
        if (key == selector ||
            std::find(address_keys.begin(), address_keys.end(), key) != address_keys.end())
            continue;
        claim.options.emplace(key, value);
    }
    return claim;
}

std::string devicePath(const std::string& path) {
    std::error_code ec;
    const auto canonical = std::filesystem::canonical(path, ec);
    return ec ? path : canonical.string();
}

std::vector<std::unique_ptr<TrackerDriver>>
openSharedTrackers(std::vector<SensorRequest> requests) {
    const auto groups = groupByDevice(requests);
    std::vector<std::unique_ptr<TrackerDriver>> out(requests.size());
    for (const auto& group : groups) {
        const SensorRequest& first = requests[group.front()];
        if (group.size() == 1) {
            const int sensor = first.claim.sensor;
            out[group.front()] = first.open(first.claim.spec, std::span(&sensor, 1));
            continue;
        }
        std::vector<int> sensors;
        for (std::size_t i : group)
            sensors.push_back(requests[i].claim.sensor);
        auto device =
            std::make_shared<SharedDevice>(first.open(first.claim.spec, sensors), sensors);
        for (std::size_t r = 0; r < group.size(); ++r)
            out[group[r]] =
                std::make_unique<SharedHandle>(device, r, requests[group[r]].claim.spec);
    }
    return out;
}

} // namespace handd::drivers
