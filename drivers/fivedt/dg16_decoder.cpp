// Data Glove 16 framing: '<' and a type letter, fixed sizes, each end confirmed by a header.
#include "drivers/fivedt/dg16_decoder.hpp"

namespace handd::drivers::fivedt {

Dg16Decoder::Dg16Decoder()
    : buffer_(4 * kDg16DataBytes) {}

std::optional<Dg16Event> Dg16Decoder::next() {
    const auto is_type = [](std::uint8_t b) { return b == 'D' || b == 'I'; };
    for (;;) {
        const auto d = buffer_.data();
        if (d.empty())
            return std::nullopt;
        if (d[0] != '<') {
            lose(1);
            continue;
        }
        if (d.size() < 2)
            return std::nullopt;
        if (!is_type(d[1])) {
            lose(1);
            continue;
        }
        const std::size_t size = d[1] == 'D' ? kDg16DataBytes : kDg16InfoBytes;
        // The end is confirmed by the next packet's header, '<' and its type letter.
        if (d.size() < size + 2)
            return std::nullopt;
        if (d[size] != '<' || !is_type(d[size + 1])) {
            lose(1);
            continue;
        }
        Dg16Event event;
        if (d[1] == 'D') {
            for (std::size_t i = 0; i < kDg16Sensors; ++i)
                event.values[i] = static_cast<std::uint16_t>((d[2 + 2 * i] << 8) | d[3 + 2 * i]);
        } else {
            // "<I", hardware major and minor, hand (bit 0: right), wired or wireless, '>'.
            event.kind = Dg16Event::Kind::Info;
            event.right = d[4] & 1;
        }
        buffer_.consume(size);
        return event;
    }
}

} // namespace handd::drivers::fivedt
