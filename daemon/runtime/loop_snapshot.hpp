// What the loop tells the rest of the daemon once a second: rates, jitter, contacts, first object.
#pragma once

#include <array>
#include <cstdint>

namespace handd::runtime {

// A recorder's file, as RecordSink's state (recording/input/record_sink.hpp); Off: none.
enum class RecordState : std::uint8_t { Off = 0, Recording = 1, Stalled = 2, Failed = 3 };

// One device's figures in a snapshot.
struct DeviceSnapshot {
    std::uint64_t samples = 0;
    double rate_hz = 0.0;            // samples a second over the last window
    std::int64_t age_ns = -1;        // at the last tick; -1 before the first sample
    std::int64_t stale_after_ns = 0; // StaleRule::staleAfterNs() at the last tick
};

struct HandDeviceFigures {
    DeviceSnapshot glove;
    DeviceSnapshot tracker;
};

// model::kMaxHands (checked in loop_stats.cpp), without the model's headers here.
inline constexpr int kSnapshotHands = 2;

// Trivially copyable so it crosses threads through a LatestSlot.
struct LoopSnapshot {
    double measured_rate_hz = 0.0;  // over the last window
    std::int64_t jitter_p99_ns = 0; // wake-up lateness over the last window
    std::int64_t jitter_max_ns = 0;
    double jitter_mean_ns = 0.0;
    std::uint64_t ticks = 0;  // since start
    std::uint64_t missed = 0; // deadlines skipped since start
    // Each hand's glove and tracker: hands[h].glove, hands[h].tracker for h < hand_count.
    std::array<HandDeviceFigures, kSnapshotHands> hands{};
    int hand_count = 1;
    std::uint64_t record_drops = 0; // records the recorders lost: full queues, failed files, stops
    RecordState input_record_state = RecordState::Off; // --record-input
    int input_record_error = 0;                        // its errno, when Failed
    RecordState frame_record_state = RecordState::Off; // --record-frames
    int frame_record_error = 0;
    std::array<int, 3> sensor_states{}; // FREE, CORRECTION, CONTACT: every hand's sensors
    bool has_object = false;
    int object_id = -1;
    std::array<double, 3> object_position{};
    int grasp_state = 0; // model::GraspState of the most-held object
    bool replaying = false;
    bool finished = false; // replay reached the end of its recording
};

} // namespace handd::runtime
