// Ascension's Flock command set, shared by the Flock of Birds and the trakSTAR: words, hemispheres.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace handd::drivers::ascension {

// Only the first byte of a record has bit 7 set.
inline constexpr std::uint8_t kPhasingBit = 0x80;

// A word: LSB byte then MSB byte, 7 data bits each, a 14-bit value left-justified in 16.
constexpr std::int16_t decodeWord(std::uint8_t lsb, std::uint8_t msb) {
    const unsigned v =
        ((static_cast<unsigned>(lsb) & 0x7Fu) << 1) | ((static_cast<unsigned>(msb) & 0x7Fu) << 8);
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(v << 1));
}

struct Hemisphere {
    std::string_view name;
    std::uint8_t axis;
    std::uint8_t sign;
};
// forward +X, aft -X, upper -Z, lower +Z, left -Y, right +Y (the Flock's Z points down).
inline constexpr std::array<Hemisphere, 6> kHemispheres{{{"forward", 0x00, 0},
                                                         {"aft", 0x00, 1},
                                                         {"upper", 0x0C, 1},
                                                         {"lower", 0x0C, 0},
                                                         {"left", 0x06, 1},
                                                         {"right", 0x06, 0}}};

// The hemisphere named name, or forward.
constexpr Hemisphere hemisphereNamed(std::string_view name) {
    for (const Hemisphere& h : kHemispheres)
        if (h.name == name)
            return h;
    return kHemispheres[0];
}

// The FBB address prefix: 0xF0+a (1..15), 0xE0+(a-16) (16..31), else 0xA0 then a.
std::vector<std::uint8_t> addressPrefix(int address);

// Full-scale position in inches: 36, 72 with position scaling 1, 144 with an ERT.
constexpr double rangeInches(bool ert, int position_scaling) {
    return ert ? 144.0 : (position_scaling == 1 ? 72.0 : 36.0);
}

} // namespace handd::drivers::ascension
