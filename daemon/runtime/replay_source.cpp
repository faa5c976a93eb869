// Ticks from an input recording: its tick schedule, its samples, its scenes and controls.
#include "daemon/runtime/replay_source.hpp"

#include "daemon/log/log.hpp"
#include "daemon/runtime/model_record.hpp"
#include "messages/convert.hpp"
#include "model/bounds.hpp"

namespace handd::runtime {

using recording::RecordType;

ReplaySource::ReplaySource(recording::InputRecording recording)
    : recording_(std::move(recording)) {
    const auto& header = recording_.header;
    if (header.handCount() > model::kMaxHands)
        throw std::runtime_error(recording_.path + ": " + std::to_string(header.handCount()) +
                                 " hands, more than the model's " +
                                 std::to_string(model::kMaxHands));
    hands_[0].glove_spec = header.glove_spec + " (replay)";
    hands_[0].tracker_spec = header.tracker_spec + " (replay)";
    for (std::size_t h = 1; h < static_cast<std::size_t>(header.handCount()); ++h) {
        hands_[h].glove_spec = header.more_hands[h - 1].glove_spec + " (replay)";
        hands_[h].tracker_spec = header.more_hands[h - 1].tracker_spec + " (replay)";
    }
}

std::string ReplaySource::gloveLayout(int hand) const {
    return hand == 0
               ? recording_.header.glove_layout
               : recording_.header.more_hands[static_cast<std::size_t>(hand - 1)].glove_layout;
}

int ReplaySource::gloveChannels(int hand) const {
    return hand == 0
               ? recording_.header.channel_count
               : recording_.header.more_hands[static_cast<std::size_t>(hand - 1)].channel_count;
}

std::string ReplaySource::truncationText() const {
    return recording_.path + ": " + recording::describeTruncation(recording_.truncation);
}

// A truncated file is said at the start, with how much of its last record is missing, and
// again by the daemon when the replay ends (Runtime::replayEndNote).
void ReplaySource::prepare(RecordedSteps& steps) {
    if (recording_.truncated) {
        std::size_t ticks = 0;
        for (const auto& step : recording_.steps)
            ticks += step.type == RecordType::Tick ? 1 : 0;
        log::runtime().warn("replay: {} is truncated: {}; it plays the {} ticks before the cut",
                            recording_.path, recording::describeTruncation(recording_.truncation),
                            ticks);
    }
    const auto& all = recording_.steps;
    while (pos_ < all.size() && all[pos_].type != RecordType::Tick)
        apply(all[pos_++], steps);
}

// Applies the recording's non-tick steps up to its next tick, and gives that tick's samples.
bool ReplaySource::next(std::int64_t, double, TickInputs& out, RecordedSteps& steps) {
    const auto& all = recording_.steps;
    while (pos_ < all.size()) {
        const auto& step = all[pos_++];
        if (step.type != RecordType::Tick) {
            apply(step, steps);
            continue;
        }
        const auto& tick = step.tick;
        out.hand_count = handCount();
        for (int h = 0; h < out.hand_count; ++h) {
            Hand& hand = hands_[static_cast<std::size_t>(h)];
            const std::uint64_t glove_seq = h == 0 ? tick.glove_seq : tick.glove_seq_1;
            const std::uint64_t tracker_seq = h == 0 ? tick.tracker_seq : tick.tracker_seq_1;
            // A sample the recorder lost keeps the previous one: the replay then differs
            // from the run, and the log says so.
            if (glove_seq != hand.samples.glove.seq) {
                if (const auto* s = recording_.glove(glove_seq, h))
                    hand.samples.glove = *s;
                else
                    log::runtime().warn("replay: glove sample {} of hand {} missing", glove_seq, h);
            }
            if (tracker_seq != hand.samples.tracker.seq) {
                if (const auto* s = recording_.tracker(tracker_seq, h))
                    hand.samples.tracker = *s;
                else
                    log::runtime().warn("replay: tracker sample {} of hand {} missing", tracker_seq,
                                        h);
            }
            hand.glove_seq.store(hand.samples.glove.seq, std::memory_order_relaxed);
            hand.tracker_seq.store(hand.samples.tracker.seq, std::memory_order_relaxed);
            out.hands[static_cast<std::size_t>(h)] = hand.samples;
        }
        out.tick_ns = tick.tick_monotonic_ns;
        out.time_s = tick.time_s;
        return true;
    }
    return false;
}

// A recorded scene, parameter set, hand, calibration or control, applied between the ticks it
// was between. A record that does not decode is skipped (the recording reader already counted
// unknown types); the replay goes on with what it has.
void ReplaySource::apply(const recording::InputRecording::Step& step, RecordedSteps& steps) {
    switch (step.type) {
    case RecordType::Scene: {
        v1::Scene scene;
        std::vector<model::Object> objects;
        std::string error;
        if (scene.ParseFromString(step.payload))
            for (const auto& o : scene.objects())
                // The run's own scene, as it had it: bit for bit (convert.hpp, Orientation).
                if (auto object =
                        messages::objectFromProto(o, error, messages::Orientation::AsWritten))
                    objects.push_back(*object);
        steps.recordedScene(std::move(objects));
        break;
    }
    case RecordType::Params: {
        v1::Params p;
        if (p.ParseFromString(step.payload))
            steps.recordedParams(messages::fromProto(p));
        break;
    }
    case RecordType::Hand:
    case RecordType::HandGeometry: {
        int h = 0;
        std::string_view payload = step.payload;
        if (step.type == RecordType::HandGeometry &&
            !recording::decodeOfHand(step.payload, h, payload))
            break;
        model::HandGeometry hand;
        if (h < handCount() && decodeHand(payload, hand) &&
            model::bounds::handProblem(hand).empty())
            steps.recordedHand(h, hand);
        break;
    }
    case RecordType::Calibration:
    case RecordType::HandCalibration: {
        int h = 0;
        std::string_view payload = step.payload;
        if (step.type == RecordType::HandCalibration &&
            !recording::decodeOfHand(step.payload, h, payload))
            break;
        model::Calibration calibration;
        if (h < handCount() && decodeCalibration(payload, calibration) &&
            model::bounds::calibrationProblem(calibration).empty())
            steps.recordedCalibration(h, calibration);
        break;
    }
    case RecordType::Placement:
    case RecordType::HandPlacement: {
        int h = 0;
        std::string_view payload = step.payload;
        if (step.type == RecordType::HandPlacement &&
            !recording::decodeOfHand(step.payload, h, payload))
            break;
        TrackerPlacement placement;
        if (h < handCount() && decodePlacement(payload, placement))
            steps.recordedPlacement(h, placement);
        break;
    }
    case RecordType::Control: {
        v1::Control control;
        if (control.ParseFromString(step.payload))
            steps.recordedControl(control);
        break;
    }
    default:
        break;
    }
}

DeviceFigures ReplaySource::glove(int hand) const {
    const Hand& h = hands_[static_cast<std::size_t>(hand)];
    return {h.glove_spec, h.glove_seq.load(std::memory_order_relaxed)};
}

DeviceFigures ReplaySource::tracker(int hand) const {
    const Hand& h = hands_[static_cast<std::size_t>(hand)];
    return {h.tracker_spec, h.tracker_seq.load(std::memory_order_relaxed)};
}

} // namespace handd::runtime
