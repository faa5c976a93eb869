// Flock of Birds protocol constants and the 7-bit word coding, shared by driver and emulator.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "drivers/ascension/ascension_words.hpp"

namespace handd::drivers::flock {

enum class Format { PositionQuaternion, PositionAngles };

constexpr std::uint8_t formatCommand(Format f) {
    return f == Format::PositionQuaternion ? ']' : 'Y';
}
constexpr int formatWords(Format f) {
    return f == Format::PositionQuaternion ? 7 : 6;
}

// Parameters of 'O' (examine) and 'P' (change).
inline constexpr std::uint8_t kParamPositionScaling = 3;
inline constexpr std::uint8_t kParamErrorCode = 10;
inline constexpr std::uint8_t kParamGroupMode = 35;
inline constexpr std::uint8_t kParamSystemStatus = 36;
inline constexpr std::uint8_t kParamAutoConfig = 50;
inline constexpr std::size_t kSystemStatusBytes = 14; // normal addressing: birds 1..14

// The values the facts give O 3 (two bytes, least significant first): 0 for 36 in full
// scale, 1 for 72 in (the extended-range transmitter's 144 in is not read from it). O 10's
// codes: 0 none, 1..35 the command set's table (PointATC3DG's check_bird_errors).
inline constexpr int kScaling36 = 0;
inline constexpr int kScaling72 = 1;
inline constexpr std::uint8_t kLastErrorCode = 35;

// Flock system status bits (O 36), one byte a bird.
inline constexpr std::uint8_t kBirdAccessible = 0x80;
inline constexpr std::uint8_t kBirdRunning = 0x40;
inline constexpr std::uint8_t kBirdReceiver = 0x20;
inline constexpr std::uint8_t kBirdErt = 0x10;

// The reply length of 'O n' per the facts; nullopt for parameters they do not give.
std::optional<std::size_t> examineReplyBytes(std::uint8_t param);

// The word coding, hemispheres, addresses and ranges are the Flock command set's, shared
// with the trakSTAR (drivers/ascension).
using ascension::addressPrefix;
using ascension::decodeWord;
using ascension::Hemisphere;
using ascension::kHemispheres;
using ascension::rangeInches;

} // namespace handd::drivers::flock
