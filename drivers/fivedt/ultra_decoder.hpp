// 5DT Data Glove Ultra (USB HID): the product id's bit field and the 64-byte input reports.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace handd::drivers::fivedt {

inline constexpr std::uint16_t kUltraVendor = 0x5D70;
inline constexpr std::uint16_t kUltraLastProduct = 0x0017;
// The facts give a 64-byte report of 16 big-endian int16 words, which fill only 32 bytes:
// the words are read from the report's start, whatever follows them.
inline constexpr std::size_t kUltraReportBytes = 64;
inline constexpr int kUltraWords = 16;
inline constexpr int kUltraMaxValue = 4095; // 12-bit values

// What the PID's bits say: 0x0001 left hand, 0x0002 wireless (with 0x0004: port B, else
// port A), 0x0010 five sensors (clear: fourteen).
struct UltraProduct {
    bool left = false;
    bool wireless = false;
    char port = 0; // 'A' or 'B' when wireless
    int sensors = 14;
};

// nullopt outside 0x0000..0x0017. Bit 0x0008, which the facts do not name, is ignored, and
// so is 0x0004 without 0x0002 (port B of no wireless link).
std::optional<UltraProduct> ultraProduct(std::uint16_t pid);
// "5DT Data Glove Ultra 14, right, wireless port A".
std::string ultraName(std::uint16_t pid);

// The word indices a glove's channels come from: 0..13 for fourteen sensors (thumb near,
// thumb far, thumb-index, ...), 0, 3, 6, 9, 12 (the near joints) for five.
std::span<const int> ultraWords(int sensors);

struct UltraReading {
    int count = 0; // 5 or 14
    std::array<std::uint16_t, 14> values{};
};

// Pure: one report in, one reading or nothing out. A report is refused (and counted, a run
// of refused reports as one resync, like a byte decoder's) when it is shorter than the
// words the glove uses or one of those words is outside 0..4095. A 65-byte report starting
// with 0 carries a report id: it is skipped. Longer reports read their first 64 bytes.
class UltraDecoder {
public:
    explicit UltraDecoder(int sensors); // 5 or 14

    std::optional<UltraReading> decode(std::span<const std::uint8_t> report);

    std::uint64_t resyncs() const { return resyncs_; }
    std::uint64_t refused() const { return refused_; }

private:
    int sensors_;
    bool in_sync_ = true;
    std::uint64_t resyncs_ = 0;
    std::uint64_t refused_ = 0;
};

} // namespace handd::drivers::fivedt
