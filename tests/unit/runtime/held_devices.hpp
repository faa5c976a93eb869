// Test devices that hold one reading: a glove of fixed channels, a tracker of a fixed pose.
#pragma once

#include <atomic>
#include <chrono>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"
#include "model/types.hpp"

namespace handd::testing {

inline std::int64_t nowNs() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// A CyberGlove22-shaped glove sending `channels` every 5 ms.
class HeldGlove final : public drivers::GloveDriver {
public:
    HeldGlove(std::string spec, std::vector<double> channels)
        : spec_(std::move(spec))
        , channels_(std::move(channels)) {}
    ~HeldGlove() override { stop(); }
    std::string spec() const override { return spec_; }
    std::string layout() const override { return "cyberglove22"; }
    int channelCount() const override { return 22; }
    void start(drivers::GloveSink sink) override {
        thread_ = std::thread([this, sink = std::move(sink)] {
            for (std::uint64_t seq = 1; !stop_; ++seq) {
                drivers::GloveSample s;
                s.seq = seq;
                s.device_time_ns = nowNs();
                s.channel_count = 22;
                for (std::size_t i = 0; i < channels_.size(); ++i)
                    s.channels[i] = channels_[i];
                sink(s);
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        });
    }
    void stop() override {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }

private:
    std::string spec_;
    std::vector<double> channels_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

// A tracker reporting `pose` every 5 ms.
class HeldTracker final : public drivers::TrackerDriver {
public:
    HeldTracker(std::string spec, model::Pose pose)
        : spec_(std::move(spec))
        , pose_(pose) {}
    ~HeldTracker() override { stop(); }
    std::string spec() const override { return spec_; }
    void start(drivers::TrackerSink sink) override {
        thread_ = std::thread([this, sink = std::move(sink)] {
            for (std::uint64_t seq = 1; !stop_; ++seq) {
                drivers::TrackerSample s;
                s.seq = seq;
                s.device_time_ns = nowNs();
                s.position = {pose_.position.x, pose_.position.y, pose_.position.z};
                s.orientation = {pose_.orientation.w, pose_.orientation.x, pose_.orientation.y,
                                 pose_.orientation.z};
                sink(s);
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        });
    }
    void stop() override {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }

private:
    std::string spec_;
    model::Pose pose_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

} // namespace handd::testing
