// FBB address prefixes of the Flock command set.
#include "drivers/ascension/ascension_words.hpp"

namespace handd::drivers::ascension {

std::vector<std::uint8_t> addressPrefix(int address) {
    if (address >= 1 && address <= 15)
        return {static_cast<std::uint8_t>(0xF0 + address)};
    if (address >= 16 && address <= 31)
        return {static_cast<std::uint8_t>(0xE0 + address - 16)};
    return {0xA0, static_cast<std::uint8_t>(address)};
}

} // namespace handd::drivers::ascension
