// The input recording file: header, then typed length-prefixed records (docs/recording.md).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"

namespace handd::recording {

// The samples as the drivers give them: a recording holds them unchanged.
using drivers::GloveSample;
using drivers::kMaxGloveChannels;
using drivers::TrackerSample;

inline constexpr std::string_view kInputRecordingMagic = "HANDDREC";
// Version 1: one hand. Version 2: two hands (the header's second hand, records 10-15, a Tick
// with both hands' samples). A one-hand run still writes version 1, byte for byte as before;
// the reader takes both.
inline constexpr std::uint16_t kInputRecordingVersion = 1;
inline constexpr std::uint16_t kInputRecordingVersionHands = 2;
// Hands a recording may hold (model::kMaxHands; this layer does not know the model).
inline constexpr int kMaxRecordedHands = 2;

// Type byte of a record. A reader skips types it does not know, so new ones may be added
// without a version bump; changing a known payload needs one.
enum class RecordType : std::uint8_t {
    Glove = 1,       // GloveSample
    Tracker = 2,     // TrackerSample
    Tick = 3,        // TickRecord: which samples one model tick used
    Scene = 4,       // opaque to this layer: the daemon's scene (a v1::Scene)
    Params = 5,      // opaque: the model parameters (a v1::Params)
    Control = 6,     // opaque: a control command applied between two ticks (a v1::Control)
    Hand = 7,        // opaque: the hand geometry the run used (daemon/runtime/model_record)
    Calibration = 8, // opaque: the glove calibration the run used
    Placement = 9,   // opaque: the tracker's placement in the scene the run used
    // Version 2: the second hand's, each payload a u8 hand index (1) and then that of the
    // one-hand record (Glove, Tracker, Hand, Calibration, Placement).
    HandGlove = 10,
    HandTracker = 11,
    HandGeometry = 13,
    HandCalibration = 14,
    HandPlacement = 15,
};

// The devices of a hand beyond the first (version 2).
struct RecordedHandDevices {
    std::string glove_spec;
    std::string glove_layout;
    std::uint16_t channel_count = 0;
    std::string tracker_spec;

    bool operator==(const RecordedHandDevices&) const = default;
};

struct InputRecordingHeader {
    std::string glove_spec;   // hand 0's devices
    std::string glove_layout; // model layout name
    std::uint16_t channel_count = 0;
    std::string tracker_spec;
    double tick_rate_hz = 0.0;
    std::string scene_source; // the scene file, or the scenario of the built-in scene
    // Hands 1.. (version 2); empty: a one-hand recording (version 1).
    std::vector<RecordedHandDevices> more_hands;

    int handCount() const { return 1 + static_cast<int>(more_hands.size()); }
};

struct TickRecord {
    std::uint64_t tick = 0;
    double time_s = 0.0; // model time of the tick
    std::int64_t tick_monotonic_ns = 0;
    std::uint64_t glove_seq = 0; // hand 0's; 0: no glove sample yet
    std::uint64_t tracker_seq = 0;
    // Hand 1's (version 2: appended to the payload when hands == 2).
    std::uint64_t glove_seq_1 = 0;
    std::uint64_t tracker_seq_1 = 0;
    std::uint8_t hands = 1;
};

struct Record {
    std::uint8_t type = 0;
    std::string payload;
};

// Where a file cut short (a crash, a full disk, a stop that gave up) ends: its last record,
// incomplete. `missing` is what its declared size lacks; a cut inside the record's 5-byte
// head leaves the size unknown, and `missing` is then what the head lacks (at least that).
struct Truncation {
    std::uint64_t offset = 0;  // where the incomplete record starts in the file
    std::uint64_t have = 0;    // of its bytes, in the file
    std::uint64_t missing = 0; // of its bytes, not in the file
    bool size_known = true;
};
// "the last record, at byte 1234, has 17 of its 57 bytes (40 cut)".
std::string describeTruncation(const Truncation& t);

// Encoding, little-endian; doubles as their IEEE-754 bit patterns, so values round-trip
// exactly.
std::string encodeHeader(const InputRecordingHeader& header); // magic + version + header block
std::string encodeRecord(RecordType type, std::string_view payload);
void appendRecord(RecordType type, std::string_view payload, std::string& out);
std::string encodeGlove(const GloveSample& sample);
std::string encodeTracker(const TrackerSample& sample);
std::string encodeTick(const TickRecord& tick);
// A hand-1 record (10, 11, 13-15): the hand's index, then the one-hand payload.
std::string encodeOfHand(int hand, std::string_view payload);

// Decoding of payloads; false when the payload is malformed.
bool decodeGlove(std::string_view payload, GloveSample& out);
bool decodeTracker(std::string_view payload, TrackerSample& out);
bool decodeTick(std::string_view payload, TickRecord& out);
// The hand index of a hand record and the rest of its payload; false when malformed.
bool decodeOfHand(std::string_view payload, int& hand, std::string_view& rest);

} // namespace handd::recording
