// Fastrak record framing: "0", station, status, then the output list's items, binary or ASCII.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "drivers/common/frame_buffer.hpp"
#include "drivers/common/pose_math.hpp"

namespace handd::drivers::fastrak {

struct DecoderConfig {
    bool binary = true;
    std::vector<int> items{2, 11, 0}; // the output list set with 'O'
    bool centimetres = false;         // 'u'; inches otherwise ('U', the default)
};

struct Record {
    int station = 0;           // 1..4
    std::uint8_t status = ' '; // ' ', or a letter (weak signal)
    std::array<double, 3> position_m{};
    Quat orientation{1.0, 0.0, 0.0, 0.0};
    bool has_position = false;
    bool has_orientation = false;
};

// Pure: bytes in, records out. Sync is a "0", a station digit and a status character,
// then fields that parse and stay plausible (finite, inside the tracker's reach, unit
// quaternions); anything else is discarded byte by byte.
class Decoder {
public:
    // Throws std::invalid_argument for an item it cannot decode.
    explicit Decoder(DecoderConfig config);

    std::size_t push(std::span<const std::uint8_t> bytes) { return buffer_.append(bytes); }
    std::size_t room() const { return buffer_.room(); }
    void dropOldest() { buffer_.discard(1); }
    std::optional<Record> next();

    std::uint64_t resyncs() const { return buffer_.resyncs(); }
    std::size_t recordSize() const { return size_; }

private:
    std::optional<Record> decode(std::span<const std::uint8_t> d) const;
    bool field(std::span<const std::uint8_t> d, std::size_t& pos, double& out) const;

    DecoderConfig config_;
    std::size_t size_;
    FrameBuffer buffer_;
};

} // namespace handd::drivers::fastrak
