// Fastrak output items and their sizes in binary and ASCII records, shared with the emulator.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace handd::drivers::fastrak {

inline constexpr int kItemSpace = 0;
inline constexpr int kItemCrLf = 1;
inline constexpr int kItemPosition = 2;
inline constexpr int kItemEuler = 4;
inline constexpr int kItemQuaternion = 11;

inline constexpr std::size_t kHeaderBytes = 3; // '0', station '1'..'4', status
inline constexpr std::size_t kAsciiFieldChars = 7;
inline constexpr int kMaxStations = 4;
inline constexpr std::size_t kStatusRecordBytes = 55;

// Bytes an item takes; nullopt for items this driver does not decode.
constexpr std::optional<std::size_t> itemBytes(int item, bool binary) {
    switch (item) {
    case kItemSpace:
        return 1;
    case kItemCrLf:
        return 2;
    case kItemPosition:
    case kItemEuler:
        return binary ? 12 : 3 * kAsciiFieldChars;
    case kItemQuaternion:
        return binary ? 16 : 4 * kAsciiFieldChars;
    default:
        return std::nullopt;
    }
}

constexpr std::size_t recordBytes(std::span<const int> items, bool binary) {
    std::size_t n = kHeaderBytes;
    for (int item : items)
        n += itemBytes(item, binary).value_or(0);
    return n;
}

} // namespace handd::drivers::fastrak
