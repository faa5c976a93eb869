// A whole input recording in memory, for replay in lockstep with the recorded ticks.
#pragma once

#include <string>
#include <vector>

#include "recording/input/input_format.hpp"

namespace handd::recording {

struct InputRecording {
    // One entry of the loop's own stream, in recorded order: a tick, or an opaque
    // scene/params/control record applied before the next tick.
    struct Step {
        RecordType type = RecordType::Tick;
        TickRecord tick;
        std::string payload; // not Tick; a hand record's (13-15) with its hand byte
    };

    std::string path; // the file it was loaded from
    InputRecordingHeader header;
    std::vector<GloveSample> gloves;     // hand 0's, in seq order
    std::vector<TrackerSample> trackers; // in seq order
    std::vector<GloveSample> gloves_1;   // hand 1's (version 2), in seq order
    std::vector<TrackerSample> trackers_1;
    std::vector<Step> steps;
    bool truncated = false;            // the file ended inside a record
    Truncation truncation;             // where, when truncated
    std::uint64_t unknown_records = 0; // of types this reader does not know, skipped

    // The sample with this seq; nullptr when absent (0, or lost by the recorder).
    const GloveSample* glove(std::uint64_t seq, int hand = 0) const;
    const TrackerSample* tracker(std::uint64_t seq, int hand = 0) const;
};

// Throws std::runtime_error naming the file when it is not a readable recording.
InputRecording loadInputRecording(const std::string& path);

} // namespace handd::recording
