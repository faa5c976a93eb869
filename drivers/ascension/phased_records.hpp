// Ascension's record framing by the phasing bit, shared by the Flock and the trakSTAR decoders.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>

#include "drivers/ascension/ascension_words.hpp"
#include "drivers/common/frame_buffer.hpp"

namespace handd::drivers::ascension {

// The next record of `size` bytes in `buffer`, as `decode(bytes)` reads it (nullopt: not a
// record, and its first byte goes). Only a record's first byte has the phasing bit, so bytes
// before a byte that has it where a later byte should be are a cut record and go (a resync).
template <class Decode>
auto nextPhasedRecord(FrameBuffer& buffer, std::size_t size, Decode&& decode)
    -> decltype(decode(buffer.data())) {
    for (;;) {
        const auto d = buffer.data();
        if (d.empty())
            return std::nullopt;
        if (!(d[0] & kPhasingBit)) {
            buffer.discard(1);
            continue;
        }
        const std::size_t seen = std::min(d.size(), size);
        std::size_t cut = 0;
        for (std::size_t i = 1; i < seen && cut == 0; ++i)
            if (d[i] & kPhasingBit)
                cut = i;
        if (cut != 0) {
            buffer.discard(cut);
            continue;
        }
        if (d.size() < size)
            return std::nullopt;
        if (auto record = decode(d)) {
            buffer.consume(size);
            return record;
        }
        buffer.discard(1);
    }
}

} // namespace handd::drivers::ascension
