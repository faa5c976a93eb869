// Data Glove Ultra reports: big-endian words checked against the 12-bit range.
#include "drivers/fivedt/ultra_decoder.hpp"

namespace handd::drivers::fivedt {
namespace {

constexpr std::array<int, 14> kWords14{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
constexpr std::array<int, 5> kWords5{0, 3, 6, 9, 12};

} // namespace

std::optional<UltraProduct> ultraProduct(std::uint16_t pid) {
    if (pid > kUltraLastProduct)
        return std::nullopt;
    UltraProduct p;
    p.left = (pid & 0x0001) != 0;
    p.wireless = (pid & 0x0002) != 0;
    if (p.wireless)
        p.port = (pid & 0x0004) ? 'B' : 'A';
    p.sensors = (pid & 0x0010) ? 5 : 14;
    return p;
}

std::string ultraName(std::uint16_t pid) {
    const auto p = ultraProduct(pid);
    if (!p)
        return "5DT Data Glove Ultra (unknown PID)";
    std::string name =
        "5DT Data Glove Ultra " + std::to_string(p->sensors) + (p->left ? ", left" : ", right");
    if (p->wireless)
        name += std::string(", wireless port ") + p->port;
    return name;
}

std::span<const int> ultraWords(int sensors) {
    if (sensors == 5)
        return kWords5;
    return kWords14;
}

UltraDecoder::UltraDecoder(int sensors)
    : sensors_(sensors == 5 ? 5 : 14) {}

std::optional<UltraReading> UltraDecoder::decode(std::span<const std::uint8_t> report) {
    if (report.size() == kUltraReportBytes + 1 && report[0] == 0)
        report = report.subspan(1);
    const auto words = ultraWords(sensors_);
    const std::size_t needed = 2 * static_cast<std::size_t>(words.back() + 1);
    UltraReading r;
    r.count = sensors_;
    bool ok = report.size() >= needed;
    for (std::size_t i = 0; ok && i < words.size(); ++i) {
        const auto w = static_cast<std::size_t>(words[i]);
        const auto v = static_cast<std::int16_t>(
            static_cast<std::uint16_t>((report[2 * w] << 8) | report[2 * w + 1]));
        ok = v >= 0 && v <= kUltraMaxValue;
        r.values[i] = static_cast<std::uint16_t>(v);
    }
    if (!ok) {
        ++refused_;
        if (in_sync_)
            ++resyncs_;
        in_sync_ = false;
        return std::nullopt;
    }
    in_sync_ = true;
    return r;
}

} // namespace handd::drivers::fivedt
