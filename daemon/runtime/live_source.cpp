// Ticks from the live devices: each device thread fills a latest-value slot, the tick reads it.
#include "daemon/runtime/live_source.hpp"

#include <stdexcept>

#include "daemon/runtime/input_recorder.hpp"
#include "os/clock.hpp"

namespace handd::runtime {

namespace {

std::vector<HandDevices> oneHand(std::unique_ptr<drivers::GloveDriver> glove,
                                 std::unique_ptr<drivers::TrackerDriver> tracker) {
    std::vector<HandDevices> hands(1);
    hands[0].glove = std::move(glove);
    hands[0].tracker = std::move(tracker);
    return hands;
}

} // namespace

LiveSource::LiveSource(std::unique_ptr<drivers::GloveDriver> glove,
                       std::unique_ptr<drivers::TrackerDriver> tracker)
    : LiveSource(oneHand(std::move(glove), std::move(tracker))) {}

LiveSource::LiveSource(std::vector<HandDevices> hands) {
    if (hands.empty() || hands.size() > hands_.size())
        throw std::invalid_argument("live source: 1 to " + std::to_string(hands_.size()) +
                                    " hands, got " + std::to_string(hands.size()));
    hand_count_ = static_cast<int>(hands.size());
    for (int h = 0; h < hand_count_; ++h) {
        Hand& hand = hands_[static_cast<std::size_t>(h)];
        hand.glove = std::move(hands[static_cast<std::size_t>(h)].glove);
        hand.tracker = std::move(hands[static_cast<std::size_t>(h)].tracker);
        if (!hand.glove || !hand.tracker)
            throw std::invalid_argument("live source: hand " + std::to_string(h) +
                                        " lacks a glove or a tracker");
        // Before start(), as the driver interfaces ask; the drivers stop before this is gone.
        hand.glove->setListener(
            [this, h](const drivers::DeviceEvent& e) { notify(h, v1::DEVICE_ROLE_GLOVE, e); });
        hand.tracker->setListener(
            [this, h](const drivers::DeviceEvent& e) { notify(h, v1::DEVICE_ROLE_TRACKER, e); });
    }
}

void LiveSource::notify(int hand, v1::DeviceRole role, const drivers::DeviceEvent& event) {
    // Later errors of a kind are only counted (the driver's health has them): no need to
    // wake anyone for them.
    if (event.kind == drivers::DeviceEvent::Kind::Error && !event.first_of_kind)
        return;
    if (!notices_.tryPush(DeviceNotice{role, hand, event, os::monotonicNs()}))
        notice_drops_.fetch_add(1, std::memory_order_relaxed);
}

bool LiveSource::nextNotice(DeviceNotice& out) {
    auto notice = notices_.tryPop();
    if (!notice)
        return false;
    out = std::move(*notice);
    return true;
}

LiveSource::~LiveSource() {
    stop();
}

void LiveSource::start() {
    if (started_)
        return;
    started_ = true;
    // Record before publishing: InputRecorder's ordering argument depends on it.
    for (int h = 0; h < hand_count_; ++h) {
        Hand& hand = hands_[static_cast<std::size_t>(h)];
        hand.glove->start([this, h, &hand](const drivers::GloveSample& s) {
            if (recorder_)
                recorder_->glove(h, s);
            hand.glove_slot.write(s);
            hand.glove_samples.fetch_add(1, std::memory_order_relaxed);
        });
        hand.tracker->start([this, h, &hand](const drivers::TrackerSample& s) {
            if (recorder_)
                recorder_->tracker(h, s);
            hand.tracker_slot.write(s);
            hand.tracker_samples.fetch_add(1, std::memory_order_relaxed);
        });
    }
}

void LiveSource::stop() {
    for (int h = 0; h < hand_count_; ++h) {
        hands_[static_cast<std::size_t>(h)].glove->stop();
        hands_[static_cast<std::size_t>(h)].tracker->stop();
    }
}

// The latest sample of each device, not interpolated: between two samples the model sees the
// same one again, and identical samples move nothing (docs/contact-model.md §8).
bool LiveSource::next(std::int64_t, double time_s, TickInputs& out, RecordedSteps&) {
    out.hand_count = hand_count_;
    for (int h = 0; h < hand_count_; ++h) {
        Hand& hand = hands_[static_cast<std::size_t>(h)];
        // A slot read leaves its target alone when nothing new came: keep the last sample.
        hand.glove_slot.read(hand.last.glove);
        hand.tracker_slot.read(hand.last.tracker);
        out.hands[static_cast<std::size_t>(h)] = hand.last;
    }
    out.tick_ns = os::monotonicNs(); // after reading the slots: sample ages stay >= 0
    out.time_s = time_s;
    return true;
}

DeviceFigures LiveSource::glove(int hand) const {
    return {at(hand).glove->spec(), at(hand).glove_samples.load(std::memory_order_relaxed)};
}

DeviceFigures LiveSource::tracker(int hand) const {
    return {at(hand).tracker->spec(), at(hand).tracker_samples.load(std::memory_order_relaxed)};
}

} // namespace handd::runtime
