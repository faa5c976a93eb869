// 5DT Data Glove 5 record framing: 0x80, five fingers, pitch, roll, checksum [, a tenth byte].
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/common/frame_buffer.hpp"

namespace handd::drivers::fivedt {

inline constexpr std::uint8_t kDg5Header = 0x80;

struct Dg5Record {
    std::array<std::uint8_t, 5> fingers{}; // thumb .. little, 0..255
    std::uint8_t pitch = 0;                // 0..255 for 0..180 degrees
    std::uint8_t roll = 0;
    std::uint8_t checksum = 0;
    std::optional<std::uint8_t> tail; // the tenth byte of 10-byte records
};

// How the checksum byte is checked. Its definition is not in the facts: the decoder learns
// it from the first records (the 8-bit sum of the seven data bytes, or of those and the
// header) and enforces it only when every one of them agreed.
enum class Dg5Checksum { Learning, DataSum, HeaderDataSum, Unchecked };

// Pure: bytes in, records out. Records are 9 or 10 bytes (sources disagree): the length is
// learnt from consecutive headers. Data bytes may equal the header, so after start and
// after every resync a record is only accepted once the next header confirms it.
class Dg5Decoder {
public:
    Dg5Decoder();

    std::size_t push(std::span<const std::uint8_t> bytes) { return buffer_.append(bytes); }
    std::size_t room() const { return buffer_.room(); }
    void dropOldest() { lose(1); }
    std::optional<Dg5Record> next();

    std::uint64_t resyncs() const { return buffer_.resyncs(); }
    std::size_t recordLength() const { return length_; } // 0 until learnt
    Dg5Checksum checksum() const { return checksum_; }

private:
    void lose(std::size_t n);
    std::optional<std::size_t> learnLength(std::span<const std::uint8_t> d);
    bool checksumOk(std::span<const std::uint8_t> d);
    Dg5Record record(std::span<const std::uint8_t> d, std::size_t length) const;

    FrameBuffer buffer_;
    std::size_t length_ = 0;
    std::size_t candidate_ = 0;
    int confirmations_ = 0;
    bool confirm_next_ = true;
    Dg5Checksum checksum_ = Dg5Checksum::Learning;
    int checked_ = 0;
    bool data_sum_ok_ = true;
    bool header_sum_ok_ = true;
};

} // namespace handd::drivers::fivedt
