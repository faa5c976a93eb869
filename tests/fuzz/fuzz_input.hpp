// What every decoder fuzz target shares: input = config byte, chunk byte, then the stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "drivers/common/frame_buffer.hpp"

namespace handd::fuzz {

// The first byte picks a decoder configuration (each target reads its own bits), the
// second the read size (1..64 bytes), so that framing is fuzzed across chunk borders.
struct FuzzInput {
    std::uint8_t config = 0;
    std::size_t chunk = 1;
    std::span<const std::uint8_t> stream;
};

inline FuzzInput splitInput(const std::uint8_t* data, std::size_t size) {
    FuzzInput in;
    if (size > 0)
        in.config = data[0];
    if (size > 1)
        in.chunk = 1 + data[1] % 64;
    if (size > 2)
        in.stream = std::span(data + 2, size - 2);
    return in;
}

// Feeds the stream chunk by chunk through feedDecoder.
template <class Decoder, class OnEvent>
void feedChunks(Decoder& d, const FuzzInput& in, OnEvent&& f) {
    for (std::size_t i = 0; i < in.stream.size(); i += in.chunk) {
        const std::size_t n = in.stream.size() - i < in.chunk ? in.stream.size() - i : in.chunk;
        drivers::feedDecoder(d, in.stream.subspan(i, n), f);
    }
}

// A broken invariant is a finding: abort so that libFuzzer keeps the input.
inline void require(bool ok) {
    if (!ok)
        std::abort();
}

} // namespace handd::fuzz
