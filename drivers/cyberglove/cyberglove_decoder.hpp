// CyberGlove framing: 'S'/'G', sensor bytes, [time stamp], [status], 0; the e s / e g errors.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/common/frame_buffer.hpp"

namespace handd::drivers::cyberglove {

inline constexpr int kMaxSensors = 22;
inline constexpr std::size_t kTimestampBytes = 5;

struct DecoderConfig {
    int sensors = 22;       // 18 or 22 (any 1..kMaxSensors decodes)
    bool timestamp = false; // 'D' on: 5 time-stamp bytes after the sensors
    bool status = false;    // 'U' on: one status byte before the terminator
};

struct Record {
    std::uint8_t header = 'S'; // 'S' streamed, 'G' polled
    int count = 0;
    std::array<std::uint8_t, kMaxSensors> sensors{};
    std::optional<std::uint64_t> stamp; // the 5 bytes big-endian, device units
    std::optional<std::uint8_t> status;
};

struct Event {
    enum class Kind { Record, Error };
    Kind kind = Kind::Record;
    Record record;             // Kind::Record
    bool sample_error = false; // Kind::Error: "e s", the reading is not valid
    bool unplugged = false;    // Kind::Error: "e g", the glove is off its interface
};

// Pure: bytes in, events out. Sync is regained after garbage by searching for a header
// whose sensor bytes are 1..254 and whose terminator sits where the configuration says.
class Decoder {
public:
    explicit Decoder(DecoderConfig config);

    std::size_t push(std::span<const std::uint8_t> bytes) { return buffer_.append(bytes); }
    std::size_t room() const { return buffer_.room(); }
    void dropOldest() { buffer_.discard(1); }
    std::optional<Event> next();

    std::uint64_t resyncs() const { return buffer_.resyncs(); }
    // Bytes of one record: header + payload + terminator.
    std::size_t recordSize() const { return payload_ + 2; }

private:
    // Outcome of reading "e[ ]s" / "e[ ]g" pairs then 0 at some offset.
    struct Tail {
        enum class State { Need, Ok, Bad } state = State::Bad;
        std::size_t end = 0; // bytes from the record start through the terminator
        bool sample_error = false;
        bool unplugged = false;
    };
    Tail errorTail(std::span<const std::uint8_t> d, std::size_t pos) const;
    Record record(std::span<const std::uint8_t> d) const;

    DecoderConfig config_;
    std::size_t payload_;
    FrameBuffer buffer_;
};

} // namespace handd::drivers::cyberglove
