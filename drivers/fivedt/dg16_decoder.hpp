// 5DT Data Glove 16 packet framing: "<D" + 16 big-endian words + 2 bytes, and "<I" info packets.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/common/frame_buffer.hpp"

namespace handd::drivers::fivedt {

inline constexpr std::size_t kDg16DataBytes = 36;
inline constexpr std::size_t kDg16InfoBytes = 7;
inline constexpr int kDg16Sensors = 16;

struct Dg16Event {
    enum class Kind { Data, Info };
    Kind kind = Kind::Data;
    std::array<std::uint16_t, kDg16Sensors> values{}; // Data
    bool right = false;                               // Info: the hand it is made for
};

// Pure: bytes in, packets out. Every packet, in sync or not, is accepted only once the
// next packet's first two bytes ('<' and a type letter) follow it where its size says it
// ends: the facts give the packets no checksum and do not define the two trailing bytes of
// a data packet, so only the next header can show that a packet was not cut short (a cut
// packet's bytes run into the next one's, whose header then sits inside the 36). A packet
// is therefore handed on when the next one begins. Bytes that fail are a resync.
class Dg16Decoder {
public:
    Dg16Decoder();

    std::size_t push(std::span<const std::uint8_t> bytes) { return buffer_.append(bytes); }
    std::size_t room() const { return buffer_.room(); }
    void dropOldest() { lose(1); }
    std::optional<Dg16Event> next();

    std::uint64_t resyncs() const { return buffer_.resyncs(); }

private:
    void lose(std::size_t n) { buffer_.discard(n); }

    FrameBuffer buffer_;
};

} // namespace handd::drivers::fivedt
