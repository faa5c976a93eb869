// Ticks from an input recording: its tick schedule, its samples, its scenes and controls.
#pragma once

#include <array>
#include <atomic>

#include "daemon/runtime/tick_source.hpp"
#include "recording/input/input_recording.hpp"

namespace handd::runtime {

// The model sees exactly the inputs of the recorded run, tick for tick, so its frames come
// out bit for bit the same (docs/recording.md).
class ReplaySource final : public TickSource {
public:
    explicit ReplaySource(recording::InputRecording recording);

    const recording::InputRecordingHeader& header() const { return recording_.header; }
    // A file cut short plays up to its last complete record; these say where it was cut.
    bool truncated() const { return recording_.truncated; }
    std::string truncationText() const;

    void prepare(RecordedSteps& steps) override;
    void start() override {}
    void stop() override {}
    bool next(std::int64_t deadline_ns, double time_s, TickInputs& out,
              RecordedSteps& steps) override;
    bool live() const override { return false; }
    int handCount() const override { return recording_.header.handCount(); }
    std::string gloveLayout(int hand = 0) const override;
    int gloveChannels(int hand = 0) const override;
    DeviceFigures glove(int hand = 0) const override;
    DeviceFigures tracker(int hand = 0) const override;

private:
    void apply(const recording::InputRecording::Step& step, RecordedSteps& steps);

    recording::InputRecording recording_;
    std::size_t pos_ = 0;
    struct Hand {
        std::string glove_spec, tracker_spec; // as the status names them: "SPEC (replay)"
        HandInputs samples;                   // the latest tick's
        std::atomic<std::uint64_t> glove_seq{0};
        std::atomic<std::uint64_t> tracker_seq{0};
    };
    std::array<Hand, model::kMaxHands> hands_;
};

} // namespace handd::runtime
