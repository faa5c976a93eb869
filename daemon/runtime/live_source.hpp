// Ticks from the live devices: each device thread fills a latest-value slot, the tick reads it.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <vector>

#include "daemon/queue/bounded_queue.hpp"
#include "daemon/runtime/latest_slot.hpp"
#include "daemon/runtime/tick_source.hpp"

namespace handd::runtime {

class InputRecorder;

// One hand's glove and tracker (each its own driver, or a handle on a shared tracker).
struct HandDevices {
    std::unique_ptr<drivers::GloveDriver> glove;
    std::unique_ptr<drivers::TrackerDriver> tracker;
};

class LiveSource final : public TickSource {
public:
    LiveSource(std::unique_ptr<drivers::GloveDriver> glove,
               std::unique_ptr<drivers::TrackerDriver> tracker);
    // hands[h] drives hand h; 1 to model::kMaxHands of them.
    explicit LiveSource(std::vector<HandDevices> hands);
    ~LiveSource() override;

    // Every sample goes to the recorder too, before its slot; before start().
    void record(InputRecorder* recorder) { recorder_ = recorder; }

    void start() override;
    void stop() override;
    bool next(std::int64_t deadline_ns, double time_s, TickInputs& out,
              RecordedSteps& steps) override;
    bool live() const override { return true; }
    int handCount() const override { return hand_count_; }
    std::string gloveLayout(int hand = 0) const override { return gloveDriver(hand).layout(); }
    int gloveChannels(int hand = 0) const override { return gloveDriver(hand).channelCount(); }
    DeviceFigures glove(int hand = 0) const override;
    DeviceFigures tracker(int hand = 0) const override;
    const drivers::DeviceHealth& gloveHealth(int hand = 0) const override {
        return gloveDriver(hand).health();
    }
    const drivers::DeviceHealth& trackerHealth(int hand = 0) const override {
        return trackerDriver(hand).health();
    }
    drivers::Handedness gloveHandedness(int hand = 0) const override {
        return gloveDriver(hand).handedness();
    }
    bool nextNotice(DeviceNotice& out) override;
    std::uint64_t noticeDrops() const override {
        return notice_drops_.load(std::memory_order_relaxed);
    }

    const drivers::GloveDriver& gloveDriver(int hand = 0) const { return *at(hand).glove; }
    const drivers::TrackerDriver& trackerDriver(int hand = 0) const { return *at(hand).tracker; }

private:
    struct Hand {
        std::unique_ptr<drivers::GloveDriver> glove;
        std::unique_ptr<drivers::TrackerDriver> tracker;
        HandInputs last; // loop thread: the latest read
        LatestSlot<drivers::GloveSample> glove_slot;
        LatestSlot<drivers::TrackerSample> tracker_slot;
        std::atomic<std::uint64_t> glove_samples{0};
        std::atomic<std::uint64_t> tracker_samples{0};
    };

    const Hand& at(int hand) const { return hands_[static_cast<std::size_t>(hand)]; }
    // Device thread: never blocks (a full queue drops the notice and counts it).
    void notify(int hand, v1::DeviceRole role, const drivers::DeviceEvent& event);

    std::array<Hand, model::kMaxHands> hands_;
    int hand_count_ = 1;
    InputRecorder* recorder_ = nullptr;
    // State changes are rare and errors are queued only the first time of each kind, so 64
    // notices hold far more than a loop tick (1 ms) can see arrive.
    queue::BoundedQueue<DeviceNotice> notices_{64};
    std::atomic<std::uint64_t> notice_drops_{0};
    bool started_ = false;
};

} // namespace handd::runtime
