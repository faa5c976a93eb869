// A whole input recording in memory, for replay in lockstep with the recorded ticks.
#include "recording/input/input_recording.hpp"

#include <algorithm>
#include <stdexcept>

#include "recording/input/input_reader.hpp"

namespace handd::recording {
namespace {

template <typename T> const T* bySeq(const std::vector<T>& samples, std::uint64_t seq) {
    const auto it = std::lower_bound(samples.begin(), samples.end(), seq,
                                     [](const T& s, std::uint64_t v) { return s.seq < v; });
    return it != samples.end() && it->seq == seq ? &*it : nullptr;
}

} // namespace

const GloveSample* InputRecording::glove(std::uint64_t seq, int hand) const {
    return bySeq(hand == 0 ? gloves : gloves_1, seq);
}
const TrackerSample* InputRecording::tracker(std::uint64_t seq, int hand) const {
    return bySeq(hand == 0 ? trackers : trackers_1, seq);
}

InputRecording loadInputRecording(const std::string& path) {
    InputRecordingReader reader(path);
    InputRecording out;
    out.path = path;
    out.header = reader.header();
    Record record;
    while (reader.next(record)) {
        const auto type = static_cast<RecordType>(record.type);
        switch (type) {
        case RecordType::Glove: {
            GloveSample s;
            if (!decodeGlove(record.payload, s))
                throw std::runtime_error(path + ": malformed glove record");
            out.gloves.push_back(s);
            break;
        }
        case RecordType::Tracker: {
            TrackerSample s;
            if (!decodeTracker(record.payload, s))
                throw std::runtime_error(path + ": malformed tracker record");
            out.trackers.push_back(s);
            break;
        }
        case RecordType::Tick: {
            InputRecording::Step step;
            if (!decodeTick(record.payload, step.tick) || step.tick.hands != out.header.handCount())
                throw std::runtime_error(path + ": malformed tick record");
            out.steps.push_back(std::move(step));
            break;
        }
        case RecordType::HandGlove:
        case RecordType::HandTracker: {
            // Only a recording of that many hands has them: elsewhere they are not ours.
            int hand = 0;
            std::string_view rest;
            if (!decodeOfHand(record.payload, hand, rest) || hand >= out.header.handCount())
                throw std::runtime_error(path + ": malformed hand sample record");
            if (type == RecordType::HandGlove) {
                GloveSample s;
                if (!decodeGlove(rest, s))
                    throw std::runtime_error(path + ": malformed glove record of hand 1");
                out.gloves_1.push_back(s);
            } else {
                TrackerSample s;
                if (!decodeTracker(rest, s))
                    throw std::runtime_error(path + ": malformed tracker record of hand 1");
                out.trackers_1.push_back(s);
            }
            break;
        }
        case RecordType::HandGeometry:
        case RecordType::HandCalibration:
        case RecordType::HandPlacement:
        case RecordType::Scene:
        case RecordType::Params:
        case RecordType::Control:
        case RecordType::Hand:
        case RecordType::Calibration:
        case RecordType::Placement:
            out.steps.push_back(InputRecording::Step{type, {}, std::move(record.payload)});
            break;
        default:
            ++out.unknown_records;
            break;
        }
    }
    out.truncated = reader.truncated();
    out.truncation = reader.truncation();
    // The writer interleaves device queues, so samples of one device are in order already;
    // sorting is a cheap guarantee for the binary searches.
    auto bySeqLess = [](const auto& a, const auto& b) { return a.seq < b.seq; };
    std::stable_sort(out.gloves.begin(), out.gloves.end(), bySeqLess);
    std::stable_sort(out.trackers.begin(), out.trackers.end(), bySeqLess);
    std::stable_sort(out.gloves_1.begin(), out.gloves_1.end(), bySeqLess);
    std::stable_sort(out.trackers_1.begin(), out.trackers_1.end(), bySeqLess);
    return out;
}

} // namespace handd::recording
